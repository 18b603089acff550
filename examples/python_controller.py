#!/usr/bin/env python3
"""A SINAR controller in plain Python (standard library only): a Braitenberg avoider.

It speaks the networked protocol of docs/protocol.md (newline-delimited JSON over TCP):

    sinar serve environments/simple.toml --iterations 5000 &
    python3 examples/python_controller.py 127.0.0.1:7878

Each frame it turns away from the side whose rays see obstacles closer (a "fear" vehicle of
Braitenberg's), and turns hard away from whatever it just touched.
"""

import json
import socket
import sys

MAX_TURN = 15.0  # degrees per iteration, the thesis's reflex bound


def braitenberg(frame, angles):
    """Direction adjustment in degrees, counter-clockwise (left) positive."""
    distances = frame["distances"]
    # Nearness 1 - d is 0 for a ray that sees nothing, 1 for an obstacle at the robot's skin.
    right = sum(1.0 - d for d, a in zip(distances, angles) if a < 0)
    left = sum(1.0 - d for d, a in zip(distances, angles) if a > 0)
    turn = 4.0 * MAX_TURN * (right - left) / max(1, len(distances) // 2)
    contact = frame.get("contact")
    if contact and contact.get("kind") == "repulsive":
        sensor = contact.get("sensor")
        # Behind the robot (no sensor) or dead ahead: any side will do.
        turn = 2 * MAX_TURN if sensor is None or angles[sensor] <= 0 else -2 * MAX_TURN
    return max(-2 * MAX_TURN, min(2 * MAX_TURN, turn))


def main():
    address = sys.argv[1] if len(sys.argv) > 1 else "127.0.0.1:7878"
    host, port = address.rsplit(":", 1)
    sock = socket.create_connection((host, int(port)), timeout=600)
    # Lockstep means one small message each way per iteration: don't let Nagle delay them.
    sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    stream = sock.makefile("rwb")

    def send(message):
        stream.write((json.dumps(message) + "\n").encode("utf-8"))
        stream.flush()

    send({"type": "hello", "protocol": 1, "client": "python braitenberg", "encoding": "json"})
    while True:
        line = stream.readline()
        if not line:
            print("the server closed the connection during the handshake", file=sys.stderr)
            return 1
        welcome = json.loads(line)
        if welcome["type"] == "welcome":
            break
        if welcome["type"] == "refused":
            print("refused: " + welcome["reason"], file=sys.stderr)
            return 1
        if welcome["type"] == "error":
            print("server: " + welcome["message"], file=sys.stderr)
    angles = welcome["angles_deg"]
    print("robot %d of %d" % (welcome["robot"], welcome["robots"]), file=sys.stderr)

    frames = 0
    for line in stream:
        message = json.loads(line)
        kind = message["type"]
        if kind == "frame":
            turn = braitenberg(message["frame"], angles)
            # Echoing the frame's iteration lets the server catch an answer out of step.
            send({"type": "command", "command": {"direction_deg": turn, "velocity_delta": 0},
                  "iteration": message["frame"]["iteration"]})
            frames += 1
        elif kind == "report":
            send({"type": "counters", "counters": {"frames": frames}})
        elif kind == "save":
            send({"type": "error", "message": "this controller has no state to save"})
        elif kind == "error":
            print("server: " + message["message"], file=sys.stderr)
        elif kind == "shutdown":
            print("%d frames answered; server: %s" % (frames, message.get("reason", "")), file=sys.stderr)
            return 0
        # "phase" and unknown messages need no answer.
    print("the server closed the connection after %d frames" % frames, file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
