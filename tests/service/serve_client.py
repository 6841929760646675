"""A small JSON-RPC client of `ctamp serve` for the service tests: starts a server (stdio or
loopback TCP or a Unix socket), sends lines and reads answers. Every wait is bounded."""

import json
import os
import re
import socket
import subprocess
import sys
import time

# Keys that hold times, which differ between two runs of the same request.
TIME_SUFFIXES = ("time_s", "_ms", "overhead_s")


def strip_times(document):
    """The document without its time fields (recursively)."""
    if isinstance(document, dict):
        return {k: strip_times(v) for k, v in document.items() if not k.endswith(TIME_SUFFIXES)}
    if isinstance(document, list):
        return [strip_times(v) for v in document]
    return document


def fail(message):
    print(f"FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)


def cli_json(ctamp, maps, *args):
    """`ctamp ARGS --maps MAPS --json`: (exit code, document)."""
    p = subprocess.run([ctamp, *args, "--maps", maps, "--json"], capture_output=True, text=True,
                       timeout=600, check=False)
    return p.returncode, json.loads(p.stdout) if p.stdout.strip() else None


class Server:
    """`ctamp serve --listen ADDRESS ...` in the background."""

    def __init__(self, ctamp, maps, *extra, listen="127.0.0.1:0"):
        self.process = subprocess.Popen(
            [ctamp, "serve", "--maps", maps, "--listen", listen, *extra],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
            text=True)
        self.address = None
        deadline = time.monotonic() + 300
        while time.monotonic() < deadline:
            line = self.process.stderr.readline()
            if not line:
                break
            m = re.search(r"listening on (\S+)", line)
            if m:
                self.address = m.group(1)
                break
        if self.address is None:
            self.process.kill()
            fail(f"the server did not start: {self.process.stderr.read()}")

    def connect(self):
        if self.address.startswith("unix:"):
            s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            s.connect(self.address[5:])
        else:
            host, port = self.address.rsplit(":", 1)
            s = socket.create_connection((host.strip("[]"), int(port)), timeout=300)
        s.settimeout(300)
        return Client(s)

    def rss_kb(self):
        with open(f"/proc/{self.process.pid}/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
        return 0

    def wait(self, timeout=120):
        """The exit code once the server ended."""
        try:
            return self.process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.process.kill()
            fail("the server did not stop")
        return None


class Client:
    """One connection: send lines, read answer lines."""

    def __init__(self, sock):
        self.sock = sock
        self.buffer = b""

    def send_line(self, text):
        self.sock.sendall(text.encode() + b"\n")

    def call(self, method, params=None, id=1):
        message = {"jsonrpc": "2.0", "id": id, "method": method}
        if params is not None:
            message["params"] = params
        self.send_line(json.dumps(message))
        return self.receive()

    def receive(self):
        """The next answer, parsed; None when the server closed the connection."""
        while b"\n" not in self.buffer:
            chunk = self.sock.recv(65536)
            if not chunk:
                return None
            self.buffer += chunk
        line, self.buffer = self.buffer.split(b"\n", 1)
        return json.loads(line)

    def close(self):
        self.sock.close()


def stdio_answers(ctamp, maps, lines, *extra):
    """Runs `ctamp serve` on stdin/stdout with `lines` as input: (exit code, answers)."""
    p = subprocess.run([ctamp, "serve", "--maps", maps, *extra],
                       input="".join(l + "\n" for l in lines), capture_output=True, text=True,
                       timeout=600, check=False)
    return p.returncode, [json.loads(l) for l in p.stdout.splitlines() if l.strip()]


def here():
    return os.path.dirname(os.path.abspath(__file__))
