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
import time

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


BUSY_RETRY = 15.0  # seconds to keep trying while the server says it is busy


class Busy(Exception):
    """The server refused as busy, or closed the connection before answering the hello."""


def handshake(host, port):
    """Connects and says hello; returns (socket, stream, welcome), raises Busy or exits."""
    sock = socket.create_connection((host, int(port)), timeout=600)
    # Lockstep means one small message each way per iteration: don't let Nagle delay them.
    sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    stream = sock.makefile("rwb")
    try:
        return sock, stream, hello(stream)
    except Busy:
        sock.close()
        raise


def hello(stream):
    """Says hello; returns the welcome, raises Busy, or exits on another refusal."""
    try:
        send(stream, {"type": "hello", "protocol": 1, "client": "python braitenberg",
                      "encoding": "json"})
        while True:
            line = stream.readline()
            if not line:
                raise Busy("the server closed the connection during the handshake")
            welcome = json.loads(line)
            if welcome["type"] == "welcome":
                return welcome
            if welcome["type"] == "refused":
                if welcome["reason"].startswith("busy"):
                    raise Busy("refused: " + welcome["reason"])
                print("refused: " + welcome["reason"], file=sys.stderr)
                sys.exit(1)
            if welcome["type"] == "error":
                print("server: " + welcome["message"], file=sys.stderr)
    except (ConnectionResetError, BrokenPipeError) as e:
        raise Busy("the server closed the connection during the handshake (%s)" % e)


def send(stream, message):
    stream.write((json.dumps(message) + "\n").encode("utf-8"))
    stream.flush()


def main():
    address = sys.argv[1] if len(sys.argv) > 1 else "127.0.0.1:7878"
    host, port = address.rsplit(":", 1)
    # A busy server (too many handshakes in progress) is tried again after 50 ms, then twice
    # as long each time, at most a second apart, for BUSY_RETRY seconds.
    give_up = time.monotonic() + BUSY_RETRY
    pause = 0.05
    while True:
        try:
            sock, stream, welcome = handshake(host, port)
            break
        except Busy as e:
            if time.monotonic() + pause >= give_up:
                print(str(e), file=sys.stderr)
                return 1
            print("%s; trying again in %d ms" % (e, pause * 1000), file=sys.stderr)
            time.sleep(pause)
            pause = min(2 * pause, 1.0)
    angles = welcome["angles_deg"]
    print("robot %d of %d" % (welcome["robot"], welcome["robots"]), file=sys.stderr)

    frames = 0
    for line in stream:
        message = json.loads(line)
        kind = message["type"]
        if kind == "frame":
            turn = braitenberg(message["frame"], angles)
            # Echoing the frame's iteration lets the server catch an answer out of step.
            send(stream, {"type": "command",
                          "command": {"direction_deg": turn, "velocity_delta": 0},
                          "iteration": message["frame"]["iteration"]})
            frames += 1
        elif kind == "report":
            send(stream, {"type": "counters", "counters": {"frames": frames}})
        elif kind == "save":
            send(stream, {"type": "error", "message": "this controller has no state to save"})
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
