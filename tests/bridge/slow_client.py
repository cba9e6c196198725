#!/usr/bin/env python3
"""A WebSocket client that never reads: it completes the foxglove.websocket.v1 handshake,
subscribes to every advertised channel from the first frame it reads, then holds the socket
open without reading for SECONDS (its receive buffer fills; the bridge must not care).
Usage: slow_client.py HOST PORT SECONDS TOKEN"""
import base64
import json
import os
import socket
import sys
import time

host, port, seconds, token = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
s = socket.create_connection((host, port), timeout=5)
s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
key = base64.b64encode(os.urandom(16)).decode()
s.sendall((f"GET /?token={token} HTTP/1.1\r\nHost: {host}:{port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
           f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n").encode())
buf = b""
while b"\r\n\r\n" not in buf:
    buf += s.recv(4096)
assert b" 101 " in buf.split(b"\r\n")[0], buf[:200]
buf = buf.split(b"\r\n\r\n", 1)[1]


def frame():
    global buf
    while True:
        if len(buf) >= 2:
            n, off = buf[1] & 0x7F, 2
            if n == 126:
                n, off = int.from_bytes(buf[2:4], "big"), 4
            elif n == 127:
                n, off = int.from_bytes(buf[2:10], "big"), 10
            if len(buf) >= off + n:
                op, data, buf = buf[0] & 0x0F, buf[off:off + n], buf[off + n:]
                return op, data
        buf += s.recv(65536)


channels = []
deadline = time.time() + 5
while time.time() < deadline and not channels:
    op, data = frame()
    if op == 1:
        m = json.loads(data)
        if m.get("op") == "advertise":
            channels = [c["id"] for c in m["channels"]]
payload = json.dumps({"op": "subscribe", "subscriptions": [{"id": i, "channelId": c} for i, c in enumerate(channels)]}).encode()
mask = os.urandom(4)
header = bytes([0x81, 0x80 | 126]) + len(payload).to_bytes(2, "big") if len(payload) > 125 else bytes([0x81, 0x80 | len(payload)])
s.sendall(header + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))
print(f"slow client: subscribed to {len(channels)} channels; not reading for {seconds} s", flush=True)
time.sleep(seconds)
s.close()
