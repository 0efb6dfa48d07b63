#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""UDP probe for tests/support/netns_test.sh: measures what a link does to datagrams.

  udp_probe.py recv ADDR PORT SECONDS   print "received N unique U reordered R delay_ms_min M median D"
  udp_probe.py send ADDR PORT N GAP_MS  send N datagrams (sequence number, CLOCK_MONOTONIC send time)

CLOCK_MONOTONIC is one clock for every network namespace of a machine, so the one-way delay
measured here is exact up to scheduling.
"""
import socket
import struct
import sys
import time


def recv(addr, port, seconds):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind((addr, port))
    s.settimeout(0.2)
    end = time.monotonic() + seconds
    seqs, delays, last, reordered = [], [], -1, 0
    quiet = 0.0
    while time.monotonic() < end:
        try:
            data, _ = s.recvfrom(2048)
        except socket.timeout:
            quiet += 0.2
            if seqs and quiet >= 0.6:  # the sender is done
                break
            continue
        quiet = 0.0
        seq, sent = struct.unpack("!Qd", data[:16])
        delays.append((time.clock_gettime(time.CLOCK_MONOTONIC) - sent) * 1e3)
        if seq < last:
            reordered += 1
        last = max(last, seq)
        seqs.append(seq)
    delays.sort()
    med = delays[len(delays) // 2] if delays else float("nan")
    low = delays[0] if delays else float("nan")
    print(f"received {len(seqs)} unique {len(set(seqs))} reordered {reordered} "
          f"delay_ms_min {low:.3f} median {med:.3f}")


def send(addr, port, n, gap_ms):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    for i in range(n):
        s.sendto(struct.pack("!Qd", i, time.clock_gettime(time.CLOCK_MONOTONIC)) + b"x" * 48,
                 (addr, port))
        if gap_ms > 0:
            time.sleep(gap_ms / 1e3)
    time.sleep(0.5)  # a shim's delayed datagrams leave from a thread of this process


if __name__ == "__main__":
    mode, addr, port = sys.argv[1], sys.argv[2], int(sys.argv[3])
    if mode == "recv":
        recv(addr, port, float(sys.argv[4]))
    else:
        send(addr, port, int(sys.argv[4]), float(sys.argv[5]))
