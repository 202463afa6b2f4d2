"""Reading a measured log: ``t``, ``q1..qn``, optionally ``qd1..qdn``, and ``tau1..taun``
(joint torques or forces, link side), as CSV with a header row or as ``.npz`` with the same
names (one 1-D array per column, or 2-D arrays ``q``, ``qd``, ``tau``).

Every problem is reported as ``file:line:column: field: message`` (:class:`LogError`);
what can be repaired (a sample with a NaN, an extra column) is dropped with a note."""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

# a log is refused when more than this share of its samples is unreadable (NaN, Inf, empty)
MAX_DROPPED = 0.05


class LogError(Exception):
    """A log cannot be used; ``problems`` are ``file:line:col: field: message`` lines."""

    def __init__(self, problems: list[str]):
        self.problems = list(problems)
        super().__init__("\n".join(self.problems))


@dataclass
class Log:
    path: str
    t: np.ndarray  # (N,) seconds, as read (host time stamps)
    q: np.ndarray  # (N, n)
    tau: np.ndarray  # (N, n)
    qd: np.ndarray | None = None  # (N, n) measured velocities, when the log has them
    lines: np.ndarray | None = None  # source line of each sample (CSV), for messages
    notes: list[str] = field(default_factory=list)

    @property
    def n_samples(self) -> int:
        return self.t.size


def columns(n: int, velocities: bool) -> list[str]:
    names = ["t"] + [f"q{j}" for j in range(1, n + 1)]
    if velocities:
        names += [f"qd{j}" for j in range(1, n + 1)]
    return names + [f"tau{j}" for j in range(1, n + 1)]


def read(path: str | Path, n: int) -> Log:
    """The log of a robot with ``n`` joints; raises :class:`LogError`."""
    path = Path(path)
    if path.suffix.lower() == ".npz":
        return _read_npz(path, n)
    return _read_csv(path, n)


def _expected(n: int) -> str:
    return f"t, q1..q{n}, optionally qd1..qd{n}, and tau1..tau{n}"


def _header(path: str, line: int, header: list[str], n: int
            ) -> tuple[dict[str, int], bool, list[str]]:
    names = [h.strip() for h in header]
    where = {}
    problems = []
    for k, h in enumerate(names):
        if h in where:
            problems.append(f"{path}:{line}:{k + 1}: header: column {h!r} appears twice")
        where.setdefault(h, k)
    velocities = any(f"qd{j}" in where for j in range(1, n + 1))
    missing = [c for c in columns(n, velocities) if c not in where]
    if missing:
        problems.append(f"{path}:{line}:1: header: no column {', '.join(missing)} (a robot with "
                        f"{n} joints needs {_expected(n)})")
    extra = [h for h in names if h not in columns(n, velocities)]
    notes = [f"{path}: columns {', '.join(extra)} are not used"] if extra else []
    if problems:
        raise LogError(problems)
    return where, velocities, notes


def _read_csv(path: Path, n: int) -> Log:
    with open(path, newline="", encoding="utf-8-sig") as fh:
        rows = list(csv.reader(fh))
    shown = str(path)
    rows_at = [(k + 1, r) for k, r in enumerate(rows) if r and any(c.strip() for c in r)]
    if not rows_at:
        raise LogError([f"{shown}:1:1: header: the file is empty (expected a header row "
                        f"{_expected(n)})"])
    header_line, header = rows_at[0]
    where, velocities, notes = _header(shown, header_line, header, n)
    wanted = columns(n, velocities)
    idx = [where[c] for c in wanted]
    width = len(header)
    problems: list[str] = []
    values, lines = [], []
    dropped: list[tuple[int, str]] = []
    for line, row in rows_at[1:]:
        if len(row) != width:
            problems.append(f"{shown}:{line}:1: row: {len(row)} fields where the header has "
                            f"{width}")
            continue
        rec = []
        bad = None
        for c, k in zip(wanted, idx):
            text = row[k].strip()
            try:
                v = float(text)
            except ValueError:
                if text == "":
                    v = float("nan")
                else:
                    problems.append(f"{shown}:{line}:{k + 1}: {c}: {text!r} is not a number")
                    bad = "error"
                    break
            if not np.isfinite(v) and bad is None:
                bad = c
            rec.append(v)
        if bad == "error":
            continue
        if bad is not None:
            dropped.append((line, bad))
            continue
        values.append(rec)
        lines.append(line)
        if len(problems) > 20:
            break
    if problems:
        raise LogError(problems[:20] + ([f"{shown}: ... and more"] if len(problems) > 20
                                        else []))
    data = np.array(values, dtype=float).reshape(-1, len(wanted))
    log = _assemble(shown, data, n, velocities, np.array(lines), dropped, notes)
    return log


def _read_npz(path: Path, n: int) -> Log:
    shown = str(path)
    try:
        archive = np.load(path, allow_pickle=False)
    except (ValueError, OSError) as exc:
        raise LogError([f"{shown}:1:1: file: not a readable .npz archive ({exc})"]) from None
    with archive:
        arrays = {k: np.asarray(archive[k]) for k in archive.files}
    velocities = "qd" in arrays or any(f"qd{j}" in arrays for j in range(1, n + 1))
    cols, problems = [], []
    if "t" not in arrays:
        problems.append(f"{shown}:1:1: t: no array 't' (expected {_expected(n)})")
    else:
        cols.append(np.ravel(arrays["t"]))
    for key in ("q", "qd", "tau") if velocities else ("q", "tau"):
        if key in arrays:
            a = arrays[key]
            if a.ndim != 2 or a.shape[1] != n:
                problems.append(f"{shown}:1:1: {key}: shape {a.shape}, expected (samples, {n})")
                continue
            cols.extend(a.T)
            continue
        for j in range(1, n + 1):
            if f"{key}{j}" not in arrays:
                problems.append(f"{shown}:1:1: {key}{j}: no array (expected {_expected(n)})")
            else:
                cols.append(np.ravel(arrays[f"{key}{j}"]))
    if not problems and len({c.size for c in cols}) != 1:
        problems.append(f"{shown}:1:1: arrays: the columns have different lengths "
                        f"({sorted({c.size for c in cols})})")
    if problems:
        raise LogError(problems)
    data = np.column_stack([c.astype(float) for c in cols])
    finite = np.isfinite(data).all(axis=1)
    wanted = columns(n, velocities)
    dropped = [(int(k), wanted[int(np.argmin(np.isfinite(data[k])))])
               for k in np.flatnonzero(~finite)]
    return _assemble(shown, data[finite], n, velocities, None, dropped, [],
                     sample_word="sample")


def _assemble(shown, data, n, velocities, lines, dropped, notes, sample_word="line"):
    total = data.shape[0] + len(dropped)
    if dropped:
        first = dropped[0]
        msg = (f"{shown}: {len(dropped)} of {total} samples have a NaN, Inf or empty field "
               f"(first: {sample_word} {first[0]}, {first[1]})")
        if len(dropped) > MAX_DROPPED * total:
            raise LogError([f"{msg}: more than {MAX_DROPPED:.0%}, the log is not usable"])
        notes = [*notes, f"{msg}: dropped, and rebuilt with the missing samples"]
    t = data[:, 0]
    q = data[:, 1:1 + n]
    qd = data[:, 1 + n:1 + 2 * n] if velocities else None
    tau = data[:, -n:]
    return Log(shown, t, q, tau, qd, lines, list(notes))
