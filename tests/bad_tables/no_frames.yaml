# expect: 2:1: frames: missing (one entry per frame j = 1..n)
name: r
title: nothing else
