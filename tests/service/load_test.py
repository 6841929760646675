"""The service under load: 10,000 requests from 8 concurrent loopback clients, valid,
invalid and cancelled mixed. Checks that every request gets exactly one answer, that the
answers equal `ctamp filter --json` / `ctamp solve --json` for the same inputs, that every
invalid request gets its error code, and that the server's resident memory stays flat
(after a warm-up, it grows by less than 16 MB over the rest of the run). Prints the
throughput and the p50/p99 latency of the filter requests (docs/PERFORMANCE.md).
Usage: load_test.py <ctamp binary> <maps> [requests [--sanitizer]]
The sanitizer build (docs/RELIABILITY.md) runs 1,000 requests with --sanitizer: there the
allocator's quarantine holds freed memory by design, so resident memory is not checked
(LeakSanitizer checks the server's leaks instead)."""

import json
import random
import sys
import threading
import time

from serve_client import Server, check, cli_json, fail, strip_times

ctamp, maps = sys.argv[1], sys.argv[2]
total = int(sys.argv[3]) if len(sys.argv) > 3 else 10000
sanitizer = "--sanitizer" in sys.argv[4:]
clients = 8
window = 16  # requests in flight per client: 8 x 16 stays below the queue of 256

# The valid requests and the command each must equal.
valid = {
    "filter_pick_place": ("filter", {"scene": "pick_place", "sequence": "pick_place"},
                          ["filter", "--scene", "pick_place", "--sequence", "pick_place"]),
    "filter_stacking": ("filter", {"scene": "stacking", "sequence": "stacking"},
                        ["filter", "--scene", "stacking", "--sequence", "stacking"]),
    "filter_unreachable": ("filter", {"scene": "pick_place", "sequence": "pick_place",
                                      "object": "cup2=1.10,-0.7,0.80,0"},
                           ["filter", "--scene", "pick_place", "--sequence", "pick_place",
                            "--object", "cup2=1.10,-0.7,0.80,0"]),
    "filter_fill_glass": ("filter", {"scene": "fill_glass", "sequence": "fill_glass"},
                          ["filter", "--scene", "fill_glass", "--sequence", "fill_glass"]),
    "solve_cutoff": ("solve", {"scene": "stacking", "sequence": "stacking", "algorithm": "dfs",
                               "max_configs": 2, "no_smooth": True},
                     ["solve", "--scene", "stacking", "--sequence", "stacking", "--algorithm",
                      "dfs", "--max-configs", "2", "--no-smooth"]),
    "solve_rejected": ("solve", {"scene": "pick_place", "sequence": "pick_place",
                                 "object": "cup2=1.10,-0.7,0.80,0"},
                       ["solve", "--scene", "pick_place", "--sequence", "pick_place",
                        "--object", "cup2=1.10,-0.7,0.80,0"]),
}
expected = {}
for name, (_, _, args) in valid.items():
    code, document = cli_json(ctamp, maps, *args)
    check(document is not None, f"{args}: no --json output (exit {code})")
    expected[name] = strip_times(document)

# The invalid requests: (the line, the error code of its answer, whether the answer's id is
# null because the line holds no readable id).
invalid = {
    "malformed": ('{"jsonrpc": "2.0", "id": ID, "method": "filter", "par', -32700, True),
    "unknown_method": ('{"jsonrpc": "2.0", "id": ID, "method": "plan_everything"}', -32601,
                       False),
    "unknown_param": ('{"jsonrpc": "2.0", "id": ID, "method": "filter", "params": '
                      '{"scene": "stacking", "sequence": "stacking", "colour": "red"}}',
                      -32602, False),
    "bad_algorithm": ('{"jsonrpc": "2.0", "id": ID, "method": "solve", "params": '
                      '{"scene": "stacking", "sequence": "stacking", "algorithm": "bfs"}}',
                      -32602, False),
    "missing_scene": ('{"jsonrpc": "2.0", "id": ID, "method": "filter", "params": '
                      '{"scene": "no_such_scene", "sequence": "stacking"}}', -32602, False),
    "outside_roots": ('{"jsonrpc": "2.0", "id": ID, "method": "filter", "params": '
                      '{"scene": "/etc/passwd", "sequence": "stacking"}}', -32602, False),
    "not_a_request": ('{"id": ID, "method": "filter"}', -32600, False),
}
# Cancelled: a search that would run for minutes, cancelled right after it is sent.
long_solve = {"scene": "pick_place", "sequence": "pick_place", "algorithm": "dfs",
              "object": "cup2=1.10,-0.7,0.80,0"}
# The mix, per 1000 requests.
mix = ([("filter_pick_place", 300), ("filter_stacking", 250), ("filter_unreachable", 150),
        ("filter_fill_glass", 120), ("solve_cutoff", 20), ("solve_rejected", 10),
        ("cancelled", 10), ("expired", 5)] +
       [(name, 135 // len(invalid)) for name in invalid])
kinds = [k for k, n in mix for _ in range(n)]

server = Server(ctamp, maps, "--queue", "256")
results = [None] * clients
rss = {}
progress = {"sent": 0}
progress_lock = threading.Lock()


def client_main(index):
    rng = random.Random(index)
    n = total // clients + (1 if index < total % clients else 0)
    plan = [rng.choice(kinds) for _ in range(n)]
    conn = server.connect()
    answers = {}
    null_answers = []
    sent_at = {}
    latencies = []
    expected_nulls = 0
    in_flight = 0

    def receive_one():
        nonlocal in_flight
        a = conn.receive()
        if a is None:
            fail(f"client {index}: the server closed the connection")
        in_flight -= 1
        if a["id"] is None:
            null_answers.append(a)
            return
        if a["id"] in answers:
            fail(f"client {index}: two answers to id {a['id']}")
        answers[a["id"]] = a
        kind = plan[a["id"]]
        if kind.startswith("filter_") and "result" in a:
            latencies.append(time.monotonic() - sent_at[a["id"]])

    for i, kind in enumerate(plan):
        while in_flight >= window:
            receive_one()
        sent_at[i] = time.monotonic()
        if kind in valid:
            method, params, _ = valid[kind]
            conn.send_line(json.dumps({"jsonrpc": "2.0", "id": i, "method": method,
                                       "params": params}))
        elif kind == "cancelled":
            conn.send_line(json.dumps({"jsonrpc": "2.0", "id": i, "method": "solve",
                                       "params": long_solve}))
            conn.send_line(json.dumps({"jsonrpc": "2.0", "method": "$/cancel",
                                       "params": {"id": i}}))
        elif kind == "expired":
            conn.send_line(json.dumps({"jsonrpc": "2.0", "id": i, "method": "solve",
                                       "params": {**long_solve, "deadline": 0.2}}))
        else:
            line, _, null_id = invalid[kind]
            conn.send_line(line.replace("ID", str(i)))
            expected_nulls += 1 if null_id else 0
        in_flight += 1
        with progress_lock:
            progress["sent"] += 1
            if progress["sent"] == total // 4:
                rss["warm"] = server.rss_kb()
    while in_flight > 0:
        receive_one()
    conn.close()
    results[index] = (plan, answers, null_answers, expected_nulls, latencies)


start = time.monotonic()
threads = [threading.Thread(target=client_main, args=(i,)) for i in range(clients)]
for t in threads:
    t.start()
for t in threads:
    t.join(timeout=1200)
    if t.is_alive():
        fail("a client did not finish")
elapsed = time.monotonic() - start
rss["end"] = server.rss_kb()

counts = {}
latencies = []
for index, result in enumerate(results):
    check(result is not None, f"client {index} failed")
    plan, answers, null_answers, expected_nulls, lat = result
    latencies += lat
    ids_with_answers = [i for i, k in enumerate(plan)
                        if not (k in invalid and invalid[k][2])]
    check(sorted(answers) == ids_with_answers,
          f"client {index}: {len(answers)} answers with ids for {len(ids_with_answers)} requests")
    check(len(null_answers) == expected_nulls,
          f"client {index}: {len(null_answers)} answers with null id, {expected_nulls} expected")
    for a in null_answers:
        check(a["error"]["code"] == -32700, f"null-id answer {a}")
    for i, kind in enumerate(plan):
        counts[kind] = counts.get(kind, 0) + 1
        if kind in invalid and invalid[kind][2]:
            continue
        a = answers[i]
        if kind in valid:
            check("result" in a, f"{kind} #{i}: {a}")
            check(strip_times(a["result"]) == expected[kind],
                  f"{kind} #{i}: differs from the command's --json")
        elif kind == "cancelled":
            check(a.get("error", {}).get("code") == -32800, f"cancelled #{i}: {a}")
        elif kind == "expired":
            check(a.get("error", {}).get("code") == -32001, f"expired #{i}: {a}")
        else:
            check(a.get("error", {}).get("code") == invalid[kind][1], f"{kind} #{i}: {a}")
            if kind in ("missing_scene",):
                check(a["error"]["data"]["file"].endswith("no_such_scene"), f"{kind}: {a}")

c = server.connect()
c.call("shutdown", id="end")
check(server.wait() == 0, "the server's exit code")
growth_mb = (rss["end"] - rss["warm"]) / 1024
check(sanitizer or growth_mb < 16, f"resident memory grew by {growth_mb:.1f} MB after the warm-up")
latencies.sort()
p50 = latencies[len(latencies) // 2] * 1000
p99 = latencies[int(len(latencies) * 0.99)] * 1000
print(f"load: {total} requests from {clients} clients in {elapsed:.1f} s "
      f"({total / elapsed:.0f} requests/s); filter latency p50 {p50:.1f} ms, p99 {p99:.1f} ms "
      f"(window {window} per client); RSS {rss['warm'] // 1024} MB after warm-up, "
      f"{rss['end'] // 1024} MB at the end")
print("load: counts " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
