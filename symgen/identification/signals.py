"""From a measured log to the samples of the identification model (Khalil & Dombre ch. 12;
Gautier 1997, "Dynamic identification of robots with power model"):

1. a uniform time base: samples read twice are dropped; the host time stamps are cleaned of
   their jitter by a running median of their drift against the period (see
   :func:`time_base`), and every signal is interpolated (cubic) onto a uniform grid, which
   fills the missing samples;
2. a zero-phase Butterworth low-pass (``scipy.signal.sosfiltfilt``) on positions (and
   measured velocities), with a cutoff five times the trajectory's bandwidth (the frequency
   below which 99.5 % of the positions' energy lies) unless one is given; velocities and
   accelerations by central differences of the filtered signals;
3. parallel decimation: the torques and every column of the observation matrix go through
   the same low-pass (cutoff 0.8 of the new Nyquist frequency) and are then sampled every
   ``m`` samples, so that the equations left are nearly uncorrelated and the standard
   deviations honest.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .log import Log, LogError

BANDWIDTH_ENERGY = 0.995
CUTOFF_PER_BANDWIDTH = 5.0
FILTER_ORDER = 4
DECIMATION_ORDER = 8
MEDIAN_WINDOW = 51
MIN_SAMPLES = 100
TRIM_PERIODS = 5.0  # filter transients: cutoff periods dropped at each end


@dataclass
class Settings:
    """What was done to the log; written into identified.yaml."""

    samples_read: int
    duplicates: int
    missing: int
    longest_gap: int  # in periods
    period: float  # s
    jitter_rms: float  # s, host time stamps against the rebuilt clock
    bandwidth_hz: float
    cutoff_hz: float
    cutoff_automatic: bool
    filter_order: int
    decimation: int
    trimmed: int  # samples dropped at each end (filter transients)
    velocities: str  # "measured" or "differentiated"
    notes: list[str] = field(default_factory=list)

    def as_dict(self) -> dict:
        return {
            "samples_read": self.samples_read, "duplicates_dropped": self.duplicates,
            "missing_rebuilt": self.missing, "longest_gap_periods": self.longest_gap,
            "period_s": _r(self.period), "rate_hz": _r(1.0 / self.period),
            "jitter_rms_s": _r(self.jitter_rms),
            "trajectory_bandwidth_hz": _r(self.bandwidth_hz), "cutoff_hz": _r(self.cutoff_hz),
            "cutoff": "automatic" if self.cutoff_automatic else "given",
            "filter": f"Butterworth order {self.filter_order}, zero phase (forward-backward)",
            "decimation": self.decimation, "trimmed_each_end": self.trimmed,
            "velocities": self.velocities,
        }


def _r(x: float) -> float:
    return float(f"{x:.6g}")


@dataclass
class Signals:
    """Uniformly sampled, filtered states and torques at the log's rate."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    settings: Settings

    def decimate(self, W: np.ndarray, tau: np.ndarray | None = None):
        """Parallel decimation of W (samples first) and the torques: (t, W, tau)."""
        from scipy import signal

        s = self.settings
        tau = self.tau if tau is None else tau
        m, trim = s.decimation, s.trimmed
        if m > 1:
            sos = signal.butter(DECIMATION_ORDER, 0.8 / m, output="sos")
            shape = W.shape
            W = signal.sosfiltfilt(sos, W.reshape(shape[0], -1), axis=0).reshape(shape)
            tau = signal.sosfiltfilt(sos, tau, axis=0)
        keep = slice(trim, self.t.size - trim, m)
        return self.t[keep], W[keep], tau[keep]


def _drop_repeats(log: Log) -> tuple[np.ndarray, ...]:
    parts = [log.q, log.tau] + ([log.qd] if log.qd is not None else [])
    data = np.hstack(parts)
    same = np.zeros(log.t.size, dtype=bool)
    same[1:] = (data[1:] == data[:-1]).all(axis=1)
    keep = ~same
    return keep, int(same.sum())


def time_base(t: np.ndarray, lines: np.ndarray | None, path: str):
    """The host time stamps ``t`` cleaned of their jitter: (times, period, jitter rms).

    The drift ``t_k - k T`` (T the median step) is a staircase: flat while samples come
    every period, one period up at each missing sample; the jitter rides on it. A running
    median keeps the staircase's steps sharp and removes the jitter (by about sqrt(51)), so
    ``k T + median(drift)`` are the sample times on the robot's clock, up to a fraction of
    the jitter, without assuming that the jitter is small against the period."""
    from scipy import ndimage

    dt = np.diff(t)
    period = float(np.median(dt))
    where = (lambda k: f"line {lines[k]}") if lines is not None else (lambda k: f"sample {k}")
    if not np.isfinite(period) or period <= 0:
        raise LogError([f"{path}: t: the median time step is {period:g} s; the time stamps "
                        "must increase (seconds)"])
    back = np.flatnonzero(dt < -3 * period)
    if back.size:
        k = int(back[0]) + 1
        raise LogError([f"{path}: t: time goes back by {-dt[k - 1]:.6g} s at {where(k)} "
                        f"({t[k - 1]:.6g} then {t[k]:.6g}; the period is {period:.3g} s): "
                        "the log is not in time order (two logs joined?)"])
    i = np.arange(t.size)
    window = min(MEDIAN_WINDOW, 2 * ((t.size - 1) // 2) + 1)

    def drift(period):
        raw = t - t[0] - i * period
        out = ndimage.median_filter(raw, size=window, mode="nearest")
        for k in range(min(window // 2, t.size)):  # near the ends, shrinking symmetric
            out[k] = np.median(raw[:2 * k + 1])  # windows: a step close to an end stays
            out[-1 - k] = np.median(raw[t.size - 1 - 2 * k:])
        return out

    # The median step is off by the jitter's noise and by the missing samples; a wrong
    # period is a slope of the drift, a missing sample a step of one period: the slope is
    # the mean rise over short spans that hold no step.
    span = window
    for _ in range(2):
        s = drift(period)
        if t.size <= 4 * span:
            break
        rise = s[span:] - s[:-span]
        flat = rise < 0.5 * period
        if flat.sum() > 0.5 * rise.size:
            period += float(np.mean(rise[flat])) / span
    s = drift(period)
    clean = t[0] + i * period + s
    # the median of a staircase can tie over a window; keep the times strictly increasing
    step = np.diff(clean)
    if step.size and step.min() <= 0:
        clean = t[0] + np.cumsum(np.concatenate([[0.0], np.maximum(step, 0.05 * period)]))
    return clean, period, float(np.sqrt(np.mean((t - clean) ** 2)))


def bandwidth(q: np.ndarray, fs: float) -> float:
    """Frequency (Hz) below which BANDWIDTH_ENERGY of the positions' energy lies (linear
    trend removed, Hann window), the largest over the joints that move."""
    from scipy import signal

    x = signal.detrend(q, axis=0)
    x = x * np.hanning(x.shape[0])[:, None]
    power = np.abs(np.fft.rfft(x, axis=0)) ** 2
    freqs = np.fft.rfftfreq(x.shape[0], 1.0 / fs)
    best = 0.0
    for j in range(q.shape[1]):
        if np.ptp(q[:, j]) < 1e-6:
            continue
        cum = np.cumsum(power[:, j])
        k = int(np.searchsorted(cum, BANDWIDTH_ENERGY * cum[-1]))
        best = max(best, float(freqs[min(k, freqs.size - 1)]))
    return best


def prepare(log: Log, cutoff_hz: float | None = None) -> Signals:
    """Uniform, filtered and differentiated signals of ``log`` (see the module text)."""
    from scipy import interpolate, signal

    notes: list[str] = []
    keep, duplicates = _drop_repeats(log)
    t = log.t[keep]
    lines = log.lines[keep] if log.lines is not None else None
    q, tau = log.q[keep], log.tau[keep]
    qd = log.qd[keep] if log.qd is not None else None
    if t.size < MIN_SAMPLES:
        raise LogError([f"{log.path}: {t.size} samples; identification needs at least "
                        f"{MIN_SAMPLES} (and many more than parameters)"])
    clean, period, jitter = time_base(t, lines, log.path)
    count = int(np.floor((clean[-1] - clean[0]) / period + 0.5)) + 1
    grid = clean[0] + np.arange(count) * period
    gaps = np.rint(np.diff(t) / period).astype(np.int64)
    missing = max(int(count - clean.size), 0)
    longest = int(gaps.max()) - 1 if gaps.size else 0
    if duplicates:
        notes.append(f"{log.path}: {duplicates} samples read twice were dropped")
    if missing:
        notes.append(f"{log.path}: {missing} missing samples were interpolated (longest gap "
                     f"{longest} samples, {longest * period:.3g} s)")
    fs = 1.0 / period

    def uniform(x):
        return interpolate.CubicSpline(clean, x, axis=0)(grid)

    q, tau = uniform(q), uniform(tau)
    qd = uniform(qd) if qd is not None else None
    bw = bandwidth(q, fs)
    automatic = cutoff_hz is None
    if automatic:
        cutoff_hz = CUTOFF_PER_BANDWIDTH * bw if bw > 0 else 0.1 * fs
        cutoff_hz = float(min(max(cutoff_hz, 4.0 * fs / grid.size), 0.2 * fs))
    if not 0 < cutoff_hz < 0.5 * fs:
        raise LogError([f"{log.path}: cutoff {cutoff_hz:g} Hz: must lie between 0 and the "
                        f"Nyquist frequency {0.5 * fs:g} Hz of the log"])
    sos = signal.butter(FILTER_ORDER, cutoff_hz / (0.5 * fs), output="sos")
    qf = signal.sosfiltfilt(sos, q, axis=0)
    if qd is not None:
        qdf = signal.sosfiltfilt(sos, qd, axis=0)
    else:
        qdf = np.gradient(qf, period, axis=0)
    qddf = np.gradient(qdf, period, axis=0)
    decimation = max(1, int(fs / (2.5 * 2.0 * cutoff_hz)))
    trim = min(int(np.ceil(TRIM_PERIODS * fs / cutoff_hz)), grid.size // 10)
    settings = Settings(
        samples_read=log.n_samples, duplicates=duplicates, missing=missing,
        longest_gap=max(longest, 0), period=period, jitter_rms=jitter, bandwidth_hz=bw,
        cutoff_hz=cutoff_hz, cutoff_automatic=automatic, filter_order=FILTER_ORDER,
        decimation=decimation, trimmed=trim,
        velocities="measured" if qd is not None else "differentiated",
        notes=notes)
    return Signals(grid, qf, qdf, qddf, tau, settings)
