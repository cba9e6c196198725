#!/usr/bin/env python3
"""What an attacker on this host tries against pivot bridge, each a real HTTP request on a raw
socket: a WebSocket upgrade without the token, with a wrong one, from another web page's
Origin (a browser would send it), and the page without the token. Each must be refused (403,
no 101); the two controls (the token, no Origin; the token and the bridge's own Origin) must
be let in. Usage: intruder.py HOST PORT TOKEN. Exit 1 if an attack got in or a control did not."""
import base64
import os
import socket
import sys

host, port, token = sys.argv[1], int(sys.argv[2]), sys.argv[3]


def request(resource, websocket=True, origin=None):
    s = socket.create_connection((host, port), timeout=5)
    head = f"GET {resource} HTTP/1.1\r\nHost: {host}:{port}\r\n"
    if websocket:
        key = base64.b64encode(os.urandom(16)).decode()
        head += (f"Upgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n"
                 "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n")
    if origin:
        head += f"Origin: {origin}\r\n"
    s.sendall((head + "\r\n").encode())
    buf = b""
    while b"\r\n" not in buf:
        chunk = s.recv(4096)
        if not chunk:
            break
        buf += chunk
    s.close()
    return int(buf.split(b" ", 2)[1]) if buf.startswith(b"HTTP/1.1 ") else 0


own = f"http://{host}:{port}"
cases = [
    ("WebSocket without the token", request("/"), False),
    ("WebSocket with a wrong token", request("/?token=" + "0" * 32), False),
    ("WebSocket from another page's Origin, with the token", request(f"/?token={token}", origin="http://evil.example"), False),
    ("the page without the token", request("/", websocket=False), False),
    ("control: WebSocket with the token, no Origin", request(f"/?token={token}"), True),
    ("control: WebSocket with the token, the bridge's own Origin", request(f"/?token={token}", origin=own), True),
]
bad = 0
for name, status, should_enter in cases:
    entered = status == 101
    ok = entered == should_enter
    bad += not ok
    print(f"{'ok  ' if ok else 'FAIL'} {name}: HTTP {status}")
sys.exit(1 if bad else 0)
