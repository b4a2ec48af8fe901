#!/usr/bin/env python3
"""Writes the seed scripts of fuzz_vehicle_commands (layout in fuzz_vehicle_commands.cpp) into
tests/fuzz/corpus/vehicle_commands/: one flight each, so mutations start from every mission state
(awaiting the operator, the approach, the tunnel, the exit, STUCK-free aborts) and every command
rule. Usage: make_vehicle_command_seeds.py [output dir]."""
import os
import struct
import sys

A, B, ZERO, MAX = 0, 1, 2, 3                   # session selectors
CONFIRM, SPEED, HOLD, ABORT, RESUME = range(5)  # command kinds
NEW, REPEAT, ID0, IDMAX = 0, 1, 2, 3           # command id selectors
NAN, INF, NINF, Z, NZ, NEG, BELOW, LO, V05, V10, V15, HI, ABOVE, HUGE, DENORM = range(15)
OPERATOR, AUTO, LINKLOSS, EMPTY, LONG, BADUTF8 = range(6)  # issuer selectors


def tick(seconds):
    """Runs `seconds` of simulated time (in 0.1 s..2.56 s records)."""
    out = b""
    left = int(round(seconds * 10))
    while left > 0:
        n = min(left, 256)
        out += bytes([0, n - 1])
        left -= n
    return out


def hb(session=A):
    return bytes([1, session])


def cmd(kind, value=V10, session=A, ident=NEW, issuer=OPERATOR, raw=None):
    out = bytes([2, session, kind, ident, value if raw is None else 255])
    if raw is not None:
        out += struct.pack(">d", raw)
    return out + bytes([issuer])


def seeds():
    to_await = hb() + tick(8)
    flown = to_await + cmd(CONFIRM) + tick(14)
    yield "fly_through", flown
    yield "speeds", (to_await + cmd(SPEED, NAN) + cmd(SPEED, INF) + cmd(SPEED, BELOW) +
                     cmd(SPEED, ABOVE) + cmd(SPEED, HI) + cmd(SPEED, LO) + cmd(SPEED, raw=1.2) +
                     cmd(CONFIRM) + tick(3) + cmd(SPEED, V05) + tick(5) + cmd(SPEED, V15) +
                     tick(10) + cmd(SPEED, V10))
    yield "duplicates", (to_await + cmd(SPEED, V05) + cmd(SPEED, V15, ident=REPEAT) +
                         cmd(CONFIRM, ident=REPEAT) + cmd(CONFIRM, ident=ID0) +
                         cmd(CONFIRM, ident=ID0) + cmd(CONFIRM, ident=IDMAX, issuer=AUTO))
    yield "hold_resume", (to_await + cmd(HOLD) + cmd(CONFIRM) + cmd(RESUME) + cmd(CONFIRM) +
                          tick(1.5) + cmd(HOLD) + tick(2) + cmd(SPEED, V05) + cmd(RESUME) +
                          tick(4) + cmd(HOLD) + cmd(RESUME) + tick(3) + cmd(ABORT) + cmd(RESUME) +
                          cmd(HOLD) + cmd(CONFIRM))
    yield "abort_inside", to_await + cmd(CONFIRM) + tick(6) + cmd(HOLD) + cmd(ABORT) + tick(4)
    yield "after_exit", flown + tick(4) + cmd(SPEED, V05) + cmd(HOLD) + cmd(RESUME) + cmd(ABORT)
    yield "sessions", (cmd(CONFIRM) + hb(B) + cmd(SPEED, V05, session=A) + tick(8) +
                       cmd(CONFIRM, session=ZERO) + cmd(CONFIRM, session=MAX) + hb(A) +
                       bytes([2, B, 7, NEW, V10, OPERATOR]) + bytes([2, B, 255, NEW, V10, OPERATOR]) +
                       cmd(CONFIRM, session=B, issuer=BADUTF8))
    yield "restarted_ground", (to_await + tick(6) + hb(A) + tick(5.2) + hb(B) +
                               cmd(CONFIRM, session=A) + cmd(CONFIRM, session=B, issuer=LONG) +
                               tick(10))
    yield "unhealthy", (to_await + bytes([3]) + tick(0.5) + cmd(CONFIRM) + bytes([3]) + tick(0.5) +
                        cmd(RESUME) + cmd(CONFIRM) + tick(6) + bytes([3]) + tick(3))
    yield "entrance_hidden", hb() + bytes([4]) + tick(8) + cmd(CONFIRM) + bytes([4]) + tick(4)
    yield "clearance_lost", to_await + cmd(CONFIRM) + tick(6) + bytes([5, 1]) + tick(3)
    yield "clearance_nan", to_await + cmd(CONFIRM) + tick(6) + bytes([5, 2]) + tick(2) + bytes([5, 0])


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "corpus", "vehicle_commands")
    os.makedirs(out, exist_ok=True)
    for name, data in seeds():
        with open(os.path.join(out, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main()
