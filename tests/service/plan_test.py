"""The service's `plan`: its answer is the document `ctamp plan --json` prints for the same
inputs (a shipped problem, with an override and options, inline YAML, a PDDL problem planned
symbolically); a bad goal is
-32602 with the goal's file, line and field; `$/cancel` and a request's deadline stop a running
plan (with one worker, the next request is served only once the plan has stopped).
Usage: plan_test.py <ctamp binary> <maps>"""

import json
import os
import sys
import tempfile
import time

from serve_client import Server, check, cli_json, stdio_answers, strip_times

ctamp, maps = sys.argv[1], sys.argv[2]
pddl = os.path.join("tests", "data", "pddl")

cases = [
    ({"scene": "regrasp_reachable"}, ["plan", "--scene", "regrasp_reachable"]),
    ({"scene": "unreachable", "max_length": 3}, ["plan", "--scene", "unreachable",
                                                  "--max-length", "3"]),
    # cup1 moved out of reach: infeasible, where the problem as shipped is solved.
    ({"scene": "regrasp_reachable", "object": "cup1=1.10,-0.70,0.89,0", "max_length": 3},
     ["plan", "--scene", "regrasp_reachable", "--object", "cup1=1.10,-0.70,0.89,0",
      "--max-length", "3"]),
    ({"domain": os.path.join(pddl, "blocksworld_domain.pddl"),
      "problem": os.path.join(pddl, "blocksworld_sussman.pddl")},
     ["plan", "--domain", os.path.join(pddl, "blocksworld_domain.pddl"), "--problem",
      os.path.join(pddl, "blocksworld_sussman.pddl")]),
]
# No time budgets per search (plan_budget 0, --plan-budget 0): which plan comes first then
# does not depend on the machine's speed (the sanitizer build is 10x slower).
cases = [({**p, "plan_budget": 0}, args + ["--plan-budget", "0"]) for p, args in cases]
lines = [json.dumps({"jsonrpc": "2.0", "id": i, "method": "plan", "params": p})
         for i, (p, _) in enumerate(cases)]
with open("data/problems/regrasp_reachable.yaml", encoding="utf-8") as f:
    problem_yaml = f.read()
lines.append(json.dumps({"jsonrpc": "2.0", "id": "inline", "method": "plan",
                         "params": {"scene_yaml": problem_yaml, "plan_budget": 0}}))
lines.append(json.dumps({"jsonrpc": "2.0", "id": "solution", "method": "plan",
                         "params": {"scene": "regrasp_reachable", "solution": True,
                                    "plan_budget": 0}}))
lines.append(json.dumps({"jsonrpc": "2.0", "id": "goal", "method": "plan", "params": {
    "scene": "regrasp", "goal_yaml": "goal:\n  - {object: cup1, on: tray}\n  - {object: cup7, "
    "on: tray}\n"}}))
code, answers = stdio_answers(ctamp, maps, lines)
check(code == 0, f"serve exited {code}")
by_id = {a["id"]: a for a in answers}
check(len(answers) == len(lines) and len(by_id) == len(lines), f"{len(answers)} answers")
for i, (params, args) in enumerate(cases):
    expected_code, expected = cli_json(ctamp, maps, *args)
    check(expected is not None, f"{args}: no --json output")
    check("result" in by_id[i], f"plan {params}: {by_id[i]}")
    got = by_id[i]["result"]
    check(strip_times(got) == strip_times(expected),
          f"plan {params}: the service's answer differs from `{' '.join(args)} --json`:\n"
          f"{json.dumps(strip_times(got), indent=1)}\nvs\n"
          f"{json.dumps(strip_times(expected), indent=1)}")
    check(list(got) == list(expected), f"plan {params}: the keys come in another order")
check([by_id[i]["result"]["outcome"] for i in range(3)] == ["solved", "infeasible", "infeasible"],
      "the cases are a solved problem and two infeasible ones")
check(strip_times(by_id["inline"]["result"]) == strip_times(by_id[0]["result"]),
      "inline YAML answers differ from the named problem")
with_solution = dict(by_id["solution"]["result"])
solution = with_solution.pop("solution")
check(strip_times(with_solution) == strip_times(by_id[0]["result"]),
      "the answer with its solution differs from the plan result")
check(solution["format"] == "ctamp-solution" and len(solution["steps"]) == 2,
      f"the plan's solution: {str(solution)[:300]}")
error = by_id["goal"].get("error", {})
check(error.get("code") == -32602, f"bad goal: {by_id['goal']}")
check(error.get("data") == {"file": "<goal_yaml>", "line": 3, "field": "goal[1].object"},
      f"bad goal: data {error.get('data')}")

# A goal file outside the roots: refused, its contents never echoed.
tmp = tempfile.mkdtemp(prefix="ctamp_plan_test_")
goal_file = os.path.join(tmp, "goal.yaml")
with open(goal_file, "w", encoding="utf-8") as f:
    f.write("goal:\n  - {object: SECRET_CUP, on: tray}\n")
# A plan that runs far longer than this test waits: DFS (no filtering) on the unreachable cup
# searches every candidate plan up to the bound, without a time limit.
long_plan = {"scene": "unreachable", "algorithm": "dfs", "max_length": 40}
server = Server(ctamp, maps, "--workers", "1", "--root", os.path.abspath("data"), "--root",
                os.path.abspath("tests"))
c = server.connect()
answer = c.call("plan", {"scene": "regrasp", "goal": goal_file}, id="outside")
check(answer.get("error", {}).get("code") == -32602 and
      answer["error"].get("data", {}).get("field") == "goal", f"goal outside the roots: {answer}")
check("SECRET_CUP" not in json.dumps(answer), f"the answer echoes the goal file: {answer}")

c.send_line(json.dumps({"jsonrpc": "2.0", "id": "long", "method": "plan", "params": long_plan}))
time.sleep(0.5)  # so that the cancel finds the plan running, not queued
c.send_line(json.dumps({"jsonrpc": "2.0", "method": "$/cancel", "params": {"id": "long"}}))
answer = c.receive()
check(answer["id"] == "long" and answer.get("error", {}).get("code") == -32800,
      f"cancelled plan: {answer}")
answer = c.call("plan", {"scene": "regrasp_reachable"}, id="after-cancel")
check(answer.get("result", {}).get("outcome") == "solved", f"after the cancel: {answer}")

answer = c.call("plan", {**long_plan, "deadline": 1.0}, id="deadline")
check(answer.get("error", {}).get("code") == -32001, f"plan past its deadline: {answer}")
answer = c.call("plan", {"scene": "regrasp_reachable"}, id="after-deadline")
check(answer.get("result", {}).get("outcome") == "solved", f"after the deadline: {answer}")
c.call("shutdown", id="bye")
check(server.wait() == 0, "shutdown")
print("plan: answers equal `ctamp plan --json`; a bad goal names file, line and field; "
      "cancel and deadline stop a running plan")
