"""SIGTERM stops `ctamp serve` cleanly: a running request is answered (within the grace),
queued ones are answered "shutting down" (-32002), the process exits 0 and removes its
Unix socket. Usage: sigterm_test.py <ctamp binary> <maps>"""

import json
import os
import signal
import sys
import tempfile
import time

from serve_client import Server, check

ctamp, maps = sys.argv[1], sys.argv[2]
path = os.path.join(tempfile.mkdtemp(prefix="ctamp_sigterm_"), "s.sock")
server = Server(ctamp, maps, "--workers", "1", "--grace", "0.5", listen="unix:" + path)
c = server.connect()
# A search that runs far longer than the grace (cup2 out of reach, DFS, no cutoff).
long_solve = {"scene": "pick_place", "sequence": "pick_place", "algorithm": "dfs",
              "object": "cup2=1.10,-0.7,0.80,0"}
for i in range(3):
    c.send_line(json.dumps({"jsonrpc": "2.0", "id": i, "method": "solve", "params": long_solve}))
time.sleep(1)  # the first request is running (or queued: both end as -32002)
server.process.send_signal(signal.SIGTERM)
answers = {}
while True:
    a = c.receive()
    if a is None:
        break
    answers[a["id"]] = a
check(set(answers) >= {0, 1, 2}, f"answers: {sorted(answers, key=str)}")
for i in range(3):
    check(answers[i]["error"]["code"] == -32002, f"request {i}: {answers[i]}")
check(server.wait() == 0, "exit code after SIGTERM")
check(not os.path.exists(path), "the socket file is removed")
print("sigterm: every request answered, exit 0, socket removed")
