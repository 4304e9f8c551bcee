#!/usr/bin/python3
"""What `deburr serve` withstands: slow and greedy clients beside a normal one.

Starts `deburr serve` on a results file, opens N hostile connections of one
kind, and while they are connected asks GET /api/runs as a normal client
would, timing the answer and reading the server's resident memory. The kinds:

  slow-head   sends a request head one header line every --every seconds
  slow-body   (with the token) a chunked body, one small chunk every --every s
  big-body    (without the token) a 100 MB chunked body as fast as it goes
  big-auth    (with the token) a 100 MB chunked body as fast as it goes
  idle        connects and sends nothing
  slow-read   asks for a run's generations and reads none of the answer

Hostile connections come from 127.0.0.1, or from --addresses distinct
loopback addresses (127.0.0.2 ...) in turn. docs/SERVICE.md has the figures.

  scripts/http_stress.py --deburr build/cli/deburr --db runs.db --kind slow-head --count 16
"""
import argparse
import os
import socket
import subprocess
import sys
import threading
import time


def start_server(deburr, db, port, extra):
    server = subprocess.Popen(
        [deburr, "serve", "--db", db, "--listen", f"127.0.0.1:{port}"] + extra,
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    for line in server.stdout:
        if "serving" in line:
            return server
    sys.exit("the server did not start: " + server.stdout.read())


def rss_mib(pid):
    with open(f"/proc/{pid}/status") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return float("nan")


def normal_request(port, timeout):
    """Seconds GET /api/runs took, and its status line."""
    start = time.monotonic()
    with socket.create_connection(("127.0.0.1", port), timeout=timeout) as s:
        s.sendall(b"GET /api/runs HTTP/1.1\r\nHost: x\r\n\r\n")
        first = s.recv(64).split(b"\r\n")[0].decode()
        while s.recv(65536):
            pass
    return time.monotonic() - start, first


def hostile(kind, port, source, token, every, stop, statuses):
    try:
        s = socket.create_connection(("127.0.0.1", port), source_address=(source, 0))
    except OSError as e:
        statuses.append(f"connect: {e.strerror}")
        return
    auth = f"Authorization: Bearer {token}\r\n".encode()
    try:
        if kind == "slow-head":
            s.sendall(b"GET /api/runs HTTP/1.1\r\nHost: x\r\n")
            while not stop.is_set() and not answered(s, every):
                s.sendall(b"X-Slow: 1\r\n")
        elif kind in ("slow-body", "big-body", "big-auth"):
            head = b"POST /api/jobs HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n"
            s.sendall(head + (auth if kind != "big-body" else b"") + b"\r\n")
            chunk = b"400\r\n" + b"#" * 1024 + b"\r\n"
            sent = 0
            while not stop.is_set() and sent < 100 << 20 and not answered(s, 0):
                s.sendall(chunk)
                sent += 1024
                if kind == "slow-body":
                    time.sleep(every)
        elif kind == "idle":
            answered(s, 3600, stop)
        elif kind == "slow-read":
            s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
            s.sendall(b"GET /api/runs/1/generations?limit=10000 HTTP/1.1\r\nHost: x\r\n\r\n")
            stop.wait()
        data = s.recv(64) if answered(s, 0 if stop.is_set() else 30) else b""
        statuses.append(data.split(b"\r\n")[0].decode() or "closed, no answer")
    except OSError as e:
        statuses.append(f"{e.strerror}")
    finally:
        s.close()


def answered(s, seconds, stop=None):
    """Whether the server sent something (or closed) within `seconds`."""
    import select
    deadline = time.monotonic() + seconds
    while True:
        left = max(0.0, min(0.1, deadline - time.monotonic()))
        if select.select([s], [], [], left)[0]:
            return True
        if time.monotonic() >= deadline or (stop is not None and stop.is_set()):
            return False


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--deburr", default="build/cli/deburr")
    parser.add_argument("--db", required=True, help="a results file with a run in it")
    parser.add_argument("--port", type=int, default=8311)
    parser.add_argument("--kind", required=True,
                        choices=["slow-head", "slow-body", "big-body", "big-auth", "idle",
                                 "slow-read"])
    parser.add_argument("--count", type=int, default=16)
    parser.add_argument("--addresses", type=int, default=1,
                        help="hostile connections come from this many loopback addresses")
    parser.add_argument("--every", type=float, default=1.0)
    parser.add_argument("--hold", type=float, default=3.0,
                        help="seconds the hostile clients are connected before the normal one asks")
    parser.add_argument("serve_args", nargs="*", help="more arguments for deburr serve")
    args = parser.parse_args()

    server = start_server(args.deburr, args.db, args.port, args.serve_args)
    token = open(args.db + ".token").read().strip()
    stop, statuses, threads = threading.Event(), [], []
    try:
        rss_before = rss_mib(server.pid)
        for i in range(args.count):
            source = "127.0.0.1" if args.addresses == 1 else f"127.0.0.{2 + i % args.addresses}"
            t = threading.Thread(target=hostile, daemon=True,
                                 args=(args.kind, args.port, source, token, args.every, stop,
                                       statuses))
            t.start()
            threads.append(t)
        time.sleep(args.hold)
        try:
            seconds, status = normal_request(args.port, 30)
        except OSError as e:
            seconds, status = float("nan"), f"no answer: {e}"
        rss_during = rss_mib(server.pid)
        stop.set()
        for t in threads:
            t.join(timeout=40)
        print(f"{args.kind} x{args.count} from {args.addresses} address(es): normal GET "
              f"{status!r} in {seconds * 1000:.0f} ms; server RSS {rss_before:.0f} -> "
              f"{rss_during:.0f} MiB; hostile answers: "
              + ", ".join(f"{statuses.count(x)}x {x!r}" for x in sorted(set(statuses))))
    finally:
        server.terminate()
        server.wait()


if __name__ == "__main__":
    main()
