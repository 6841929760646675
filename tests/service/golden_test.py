"""The service answers a request with the document `--json` prints for the same command:
`solve --json` and `filter --json` against `ctamp serve` on stdin/stdout, and the
inline forms (scene_yaml, sequence_text) against the named ones.
Usage: golden_test.py <ctamp binary> <maps>"""

import json
import sys

from serve_client import check, cli_json, stdio_answers, strip_times

ctamp, maps = sys.argv[1], sys.argv[2]

cases = [
    ("solve", {"scene": "stacking", "sequence": "stacking", "algorithm": "saf", "seed": 2},
     ["solve", "--scene", "stacking", "--sequence", "stacking", "--algorithm", "saf",
      "--seed", "2"]),
    ("solve", {"scene": "pick_place", "sequence": "pick_place", "algorithm": "dfs",
               "max_configs": 3, "no_smooth": True},
     ["solve", "--scene", "pick_place", "--sequence", "pick_place", "--algorithm", "dfs",
      "--max-configs", "3", "--no-smooth"]),
    ("filter", {"scene": "stacking", "sequence": "stacking"},
     ["filter", "--scene", "stacking", "--sequence", "stacking"]),
    ("filter", {"scene": "pick_place", "sequence": "pick_place",
                "object": ["cup2=1.10,-0.7,0.80,0"]},
     ["filter", "--scene", "pick_place", "--sequence", "pick_place", "--object",
      "cup2=1.10,-0.7,0.80,0"]),
]
lines = [json.dumps({"jsonrpc": "2.0", "id": i, "method": m, "params": p})
         for i, (m, p, _) in enumerate(cases)]
with open("data/scenes/pick_place.yaml", encoding="utf-8") as f:
    scene_yaml = f.read()
with open("data/sequences/pick_place.txt", encoding="utf-8") as f:
    sequence_text = f.read()
lines.append(json.dumps({"jsonrpc": "2.0", "id": "inline", "method": "filter",
                         "params": {"scene_yaml": scene_yaml, "sequence_text": sequence_text}}))
lines.append(json.dumps({"jsonrpc": "2.0", "id": "named", "method": "filter",
                         "params": {"scene": "pick_place", "sequence": "pick_place"}}))
code, answers = stdio_answers(ctamp, maps, lines)
check(code == 0, f"serve exited {code}")
by_id = {a["id"]: a for a in answers}
check(len(answers) == len(lines) and len(by_id) == len(lines), f"{len(answers)} answers")
for i, (method, params, args) in enumerate(cases):
    expected_code, expected = cli_json(ctamp, maps, *args)
    check(expected is not None, f"{args}: no --json output")
    check("result" in by_id[i], f"{method} {params}: {by_id[i]}")
    got = by_id[i]["result"]
    check(strip_times(got) == strip_times(expected),
          f"{method} {params}: the service's answer differs from `{' '.join(args)} --json`:\n"
          f"{json.dumps(strip_times(got), indent=1)}\nvs\n"
          f"{json.dumps(strip_times(expected), indent=1)}")
    check(list(got) == list(expected), f"{method}: the keys come in another order")
inline, named = by_id["inline"]["result"], by_id["named"]["result"]
check(inline["scene"] == "<scene_yaml>" and inline["sequence"] == "<sequence_text>",
      f"inline file names: {inline['scene']}, {inline['sequence']}")
for key in ("scene", "sequence"):
    inline.pop(key)
    named.pop(key)
check(strip_times(inline) == strip_times(named), "inline text answers differ from named files")
print(f"golden: {len(cases)} answers equal the --json documents; inline equals named")
