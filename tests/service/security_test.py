"""Safe by default: request files only under the allowed roots (a path outside, `..`
escapes, a symlink out refused), errors never echo file contents, oversized and deeply
nested lines refused, a token demanded when configured, a non-loopback address refused
without a token, the Unix socket owner-only; after each refusal the server keeps serving.
Usage: security_test.py <ctamp binary> <maps>"""

import json
import os
import stat
import subprocess
import sys
import tempfile

from serve_client import Server, check, fail

ctamp, maps = sys.argv[1], sys.argv[2]
tmp = tempfile.mkdtemp(prefix="ctamp_security_")
root = os.path.join(tmp, "root")
outside = os.path.join(tmp, "outside")
os.makedirs(root)
os.makedirs(outside)
with open(os.path.join(outside, "secret.yaml"), "w", encoding="utf-8") as f:
    f.write("TOP_SECRET_KEY: 1\n")
with open(os.path.join(root, "inside.yaml"), "w", encoding="utf-8") as f:
    f.write("TOP_SECRET_KEY: 1\n")
os.symlink(os.path.join(outside, "secret.yaml"), os.path.join(root, "link.yaml"))
data = os.path.abspath("data")


def expect_refused(client, params, what, field="scene", code=-32602):
    answer = client.call("filter", params, id=what)
    check("error" in answer, f"{what}: not refused: {answer}")
    error = answer["error"]
    check(error["code"] == code, f"{what}: code {error['code']}: {error}")
    text = json.dumps(answer)
    check("TOP_SECRET_KEY" not in text and "root:x:0" not in text,
          f"{what}: the answer echoes file contents: {text}")
    if field is not None:
        check(error.get("data", {}).get("field") == field, f"{what}: field: {error}")
    # The server keeps serving.
    ok = client.call("filter", {"scene": "pick_place", "sequence": "pick_place"}, id="ok")
    check(ok.get("result", {}).get("consistent") is True, f"after {what}: {ok}")


server = Server(ctamp, maps, "--root", root, "--root", data, "--max-request-bytes", "4096")
c = server.connect()
seq = {"sequence": "pick_place"}
expect_refused(c, {"scene": "/etc/passwd", **seq}, "absolute path outside")
expect_refused(c, {"scene": os.path.join(outside, "secret.yaml"), **seq}, "outside the roots")
expect_refused(c, {"scene": os.path.join(root, "..", "outside", "secret.yaml"), **seq},
               ".. escape")
expect_refused(c, {"scene": os.path.join(root, "link.yaml"), **seq}, "symlink out")
expect_refused(c, {"scene": "pick_place", "sequence": "../../../../etc/passwd"},
               "sequence .. escape", field="sequence")
# Inside the roots, a file that is no scene: the error names file and field, not contents.
answer = c.call("filter", {"scene": os.path.join(root, "inside.yaml"), **seq}, id="inside")
check(answer["error"]["code"] == -32602 and "data" in answer["error"], f"inside: {answer}")
check(answer["error"]["data"]["file"].endswith("inside.yaml"), f"inside: {answer}")
check("TOP_SECRET_KEY" not in json.dumps(answer), f"inside: echoes the file: {answer}")
# Oversized and too deeply nested lines.
c.send_line(json.dumps({"jsonrpc": "2.0", "id": 5, "method": "filter",
                        "params": {"scene_yaml": "x" * 10000, **seq}}))
answer = c.receive()
check(answer["error"]["code"] == -32600 and answer["id"] is None, f"oversized: {answer}")
c.send_line('{"jsonrpc": "2.0", "id": 6, "method": "filter", "params": ' + "[" * 100 +
            "]" * 100 + "}")
check(c.receive()["error"]["code"] == -32700, "deep nesting")
c.send_line("this is not json")
check(c.receive()["error"]["code"] == -32700, "malformed")
check(c.call("no_such_method", {}, id=7)["error"]["code"] == -32601, "unknown method")
check(c.call("filter", {"scene": "pick_place", **seq, "out": "/tmp/x"}, id=8)["error"]["data"]
      ["field"] == "out", "a param that writes files is unknown")
ok = c.call("filter", {"scene": "pick_place", "sequence": "pick_place"}, id="last")
check(ok["result"]["consistent"] is True, f"still serving: {ok}")
c.call("shutdown", id="bye")
check(server.wait() == 0, "shutdown")

# A token: wrong or missing refused (-32003), right served; the token file must be 0600.
token_file = os.path.join(tmp, "token")
with open(token_file, "w", encoding="utf-8") as f:
    f.write("s3cr3t-t0ken-0123456789\n")
os.chmod(token_file, 0o644)
p = subprocess.run([ctamp, "serve", "--maps", maps, "--token-file", token_file],
                   capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)
check(p.returncode == 2 and "chmod 600" in p.stderr, f"a readable token file: {p.stderr}")
os.chmod(token_file, 0o600)
server = Server(ctamp, maps, "--token-file", token_file)
c = server.connect()
params = {"scene": "pick_place", "sequence": "pick_place"}
check(c.call("filter", params, id=1)["error"]["code"] == -32003, "no token")
check(c.call("filter", {**params, "token": "wrong"}, id=2)["error"]["code"] == -32003,
      "wrong token")
check(c.call("shutdown", {"token": "wrong"}, id=3)["error"]["code"] == -32003,
      "shutdown with a wrong token")
answer = c.call("filter", {**params, "token": "s3cr3t-t0ken-0123456789"}, id=4)
check(answer["result"]["consistent"] is True, f"right token: {answer}")
c.call("shutdown", {"token": "s3cr3t-t0ken-0123456789"}, id=5)
check(server.wait() == 0, "shutdown with the token")

# Another address than loopback needs a token (refused before anything is bound).
p = subprocess.run([ctamp, "serve", "--maps", maps, "--listen", "0.0.0.0:0"],
                   capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)
check(p.returncode == 2 and "--token-file" in p.stderr, f"0.0.0.0 without a token: {p.stderr}")

# The Unix socket is owner-only, and removed at the end.
path = os.path.join(tmp, "ctamp.sock")
server = Server(ctamp, maps, listen="unix:" + path)
mode = os.stat(path).st_mode
check(stat.S_ISSOCK(mode) and stat.S_IMODE(mode) == 0o600, f"socket mode {oct(mode)}")
c = server.connect()
check(c.call("robot_info", {}, id=1).get("result") is not None, "robot_info on the socket")
c.call("shutdown", id=2)
check(server.wait() == 0 and not os.path.exists(path), "the socket is removed")
print("security: every refusal answered with an error object; the server kept serving")
