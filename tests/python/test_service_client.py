"""The planning service from Python's standard library (http.client), as an integrator's client
would talk to it."""

import http.client
import json

import opapack


def request(port, method, path, body=None):
    connection = http.client.HTTPConnection("127.0.0.1", port, timeout=600)
    connection.request(method, path, body=None if body is None else json.dumps(body), headers={"Content-Type": "application/json"})
    reply = connection.getresponse()
    data = json.loads(reply.read())
    connection.close()
    return reply.status, data


def test_health_plan_errors_and_a_graceful_stop(server, catalog):
    status, health = request(server.port, "GET", "/v1/health")
    assert status == 200 and health["status"] == "ok" and "hm" in health["methods"]

    buffer = catalog.ids("kitchen")[:5]
    status, plan = request(server.port, "POST", "/v1/plan", {"container_cm": [32, 32, 30], "method": "hm", "buffer": buffer, "placed": []})
    assert status == 200 and plan["status"] == "ok", plan
    assert plan["object"] in buffer
    assert len(plan["translation_m"]) == 3 and len(plan["quaternion_wxyz"]) == 4

    # The decision is the one opapack.Env and Planner make for the same empty box and buffer.
    env = opapack.Env(subset="kitchen")
    env.reset(options={"sequence": buffer})
    action = opapack.Planner("hm").decide(env)
    env.step(action)
    placed = env.placements()[0]
    assert (placed["object"], placed["orientation"], placed["cell"], placed["z_m"]) == \
           (plan["object"], plan["placement"]["orientation"], tuple(plan["placement"]["cell"]), plan["placement"]["z_m"])

    status, placed_plan = request(server.port, "POST", "/v1/plan", {
        "container_cm": [32, 32, 30], "method": "hm", "buffer": buffer[1:],
        "placed": [{"id": plan["object"], "translation_m": plan["translation_m"], "quaternion_wxyz": plan["quaternion_wxyz"]}]})
    assert status == 200 and placed_plan["status"] == "ok"

    status, error = request(server.port, "POST", "/v1/plan", {"container_cm": [32, 32, 30], "method": "nope", "buffer": buffer})
    assert status == 400 and error["error"]["field"] == "method"
    status, error = request(server.port, "POST", "/v1/plan", {"container_cm": [32, 32], "method": "hm", "buffer": buffer})
    assert 400 <= status < 500 and "container_cm" in error["error"]["field"]
    status, _ = request(server.port, "GET", "/v1/health")
    assert status == 200

    code, out = server.stop()
    assert code == 0 and "stopped after" in out
