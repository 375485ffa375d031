#!/usr/bin/python3
"""`tsg serve` from a client that is not our server's code: Python on Debian's websockets
(10.4, asyncio API) and msgpack, speaking NanoVer's protocol as its own clients do (binary
WebSocket messages, one MessagePack map each, keyed frame / state / command). Loopback only.
Run by ctest (tests/CMakeLists.txt) with TSG_BINARY and TSG_EXAMPLES_DIR set."""

import asyncio
import json
import math
import os
import socket
import struct
import subprocess
import sys
import tempfile
import time
import unittest

import msgpack
import websockets

TSG = os.environ["TSG_BINARY"]
EXAMPLES = os.environ["TSG_EXAMPLES_DIR"]
TIMEOUT = 60  # seconds for anything to happen: generous, the sanitizer builds are slow


def floats(b):
    return struct.unpack("<%df" % (len(b) // 4), b)


class Server:
    """A `tsg serve` process on a free port of 127.0.0.1."""

    def __init__(self, scene, *args):
        self.dir = tempfile.TemporaryDirectory()
        port_file = os.path.join(self.dir.name, "port")
        self.log = open(os.path.join(self.dir.name, "log"), "w+")
        self.process = subprocess.Popen(
            [TSG, "serve", os.path.join(EXAMPLES, scene), "--port", "0", "--port-file", port_file,
             *args], stdout=self.log, stderr=subprocess.STDOUT)
        deadline = time.time() + TIMEOUT
        while not os.path.exists(port_file):
            if self.process.poll() is not None or time.time() > deadline:
                raise RuntimeError("tsg serve did not start:\n" + self.output())
            time.sleep(0.05)
        with open(port_file) as f:
            self.port = int(f.read())
        self.url = "ws://127.0.0.1:%d/" % self.port

    def output(self):
        if self.log.closed:
            return self.text
        self.log.flush()
        self.log.seek(0)
        return self.log.read()

    def stop(self):
        self.process.send_signal(2)  # Ctrl-C
        try:
            self.process.wait(TIMEOUT)
        except subprocess.TimeoutExpired:
            self.process.kill()
            raise
        finally:
            self.text = self.output()
            self.log.close()
            self.dir.cleanup()
        return self.process.returncode


class Client:
    """A NanoVer client: keeps the merged frame and the shared state as messages come."""

    def __init__(self, ws):
        self.ws = ws
        self.frame = {}
        self.state = {}
        self.replies = {}
        self.frames_seen = 0
        self.next_id = 1

    opened = []  # every connection a test made, closed when it ends (run)

    @classmethod
    async def connect(cls, url, **kw):
        c = cls(await websockets.connect(url, max_size=None, close_timeout=1, **kw))
        Client.opened.append(c.ws)
        return c

    async def receive(self):
        m = msgpack.unpackb(await asyncio.wait_for(self.ws.recv(), TIMEOUT))
        if "frame" in m:
            f = m["frame"]
            if f.get("frame.index") == 0:
                self.frame = {}
            self.frame.update(f)
            self.frames_seen += 1
        if "state" in m:
            for k, v in m["state"]["updates"].items():
                self.state[k] = v
            for k in m["state"]["removals"]:
                self.state.pop(k, None)
        if "command" in m:
            self.replies[m["command"]["request"]["id"]] = m["command"]
        return m

    async def until(self, condition, what):
        deadline = time.time() + TIMEOUT
        while not condition():
            if time.time() > deadline:
                raise AssertionError("timed out waiting for " + what)
            await self.receive()

    async def command(self, name, **arguments):
        i = self.next_id
        self.next_id += 1
        await self.send({"command": {"request": {"name": name, "arguments": arguments, "id": i}}})
        await self.until(lambda: i in self.replies, "the reply to " + name)
        return self.replies.pop(i)

    async def send(self, message):
        await self.ws.send(msgpack.packb(message))

    def positions(self):
        p = floats(self.frame["particle.positions"])
        return [p[3 * i:3 * i + 3] for i in range(len(p) // 3)]


def run(coroutine):
    """Runs a test's client side; its connections are closed when it ends (websockets would
    otherwise wait for each to time out)."""
    async def closing():
        try:
            return await coroutine
        finally:
            for ws in Client.opened:
                await ws.close()
            Client.opened.clear()
    return asyncio.run(closing())


def initial_particles(scene):
    """The scene's particles at cycle 0 in nm, from `tsg run --cycles 0`'s extended XYZ."""
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([TSG, "run", os.path.join(EXAMPLES, scene), "--cycles", "0", "--out", out,
                        "--quiet"], check=True, capture_output=True)
        xyz = [f for f in os.listdir(out) if f.endswith(".xyz")][0]
        with open(os.path.join(out, xyz)) as f:
            lines = f.read().splitlines()
    assert "length_unit=angstrom" in lines[1] and "particle=C" in lines[1], lines[1]
    return [tuple(float(x) / 10 for x in l.split()[1:4]) for l in lines[2:] if l[0] == "C"]


class Frames(unittest.TestCase):
    def test_the_first_frame_is_the_whole_scene_in_nanometres(self):
        server = Server("cantilever.toml", "--paused", "--hands", "0")
        try:
            async def check():
                c = await Client.connect(server.url)
                await c.until(lambda: "particle.count" in c.frame, "the first frame")
                return c.frame
            frame = run(check())
        finally:
            server.stop()
        expected = initial_particles("cantilever.toml")
        self.assertEqual(frame["frame.index"], 0)
        self.assertEqual(frame["particle.count"], len(expected))
        got = floats(frame["particle.positions"])
        self.assertEqual(len(got), 3 * len(expected))
        for i, p in enumerate(expected):  # float32 of nm: 1e-6 relative, 1e-3 nm near zero
            for k in range(3):
                self.assertAlmostEqual(got[3 * i + k], p[k], delta=1e-3 + 1e-6 * abs(p[k]))
        # The cantilever: 100 particles a diameter (24 nm) apart along x, 2.376 um end to end.
        xs = got[0::3]
        self.assertAlmostEqual(max(xs) - min(xs), 99 * 24.0, delta=1e-3)
        pairs = struct.unpack("<%dI" % (len(frame["bond.pairs"]) // 4), frame["bond.pairs"])
        self.assertGreater(len(pairs), 0)
        self.assertLess(max(pairs), len(expected))
        self.assertEqual(len(frame["particle.colors"]), 4 * len(expected))
        self.assertEqual(len(frame["particle.radii"]), 4 * len(expected))
        self.assertAlmostEqual(floats(frame["particle.radii"])[0], 12.0, places=4)

    def test_later_frames_carry_only_what_changes(self):
        server = Server("cantilever.toml")
        try:
            async def check():
                c = await Client.connect(server.url)
                first = await c.receive()  # the whole state: where the scene stands in the room
                self.assertEqual(list(first["state"]["updates"]), ["scene"])
                self.assertEqual(len(first["state"]["updates"]["scene"]), 10)
                self.assertEqual(first["state"]["removals"], [])
                indices, keys = [], set()
                while len(indices) < 4:
                    m = await c.receive()
                    if "frame" in m:
                        indices.append(m["frame"]["frame.index"])
                        if len(indices) > 1:
                            keys |= set(m["frame"])
                return indices, keys
            indices, keys = run(check())
        finally:
            server.stop()
        self.assertEqual(indices[0], 0)
        self.assertEqual(indices[1:], sorted(indices[1:]))
        self.assertTrue(all(i > 0 for i in indices[1:]))
        self.assertNotIn("bond.pairs", keys)
        self.assertIn("particle.positions", keys)


class Interactions(unittest.TestCase):
    def test_an_interaction_pulls_the_free_end_and_leaves_with_its_user(self):
        server = Server("cantilever.toml")
        try:
            async def check():
                c = await Client.connect(server.url)
                watcher = await Client.connect(server.url)
                await c.until(lambda: "particle.count" in c.frame, "the first frame")
                xs = [p[0] for p in c.positions()]
                end = xs.index(max(xs))
                start = c.positions()[end]
                target = [start[0], start[1] + 100.0, start[2]]  # 100 nm up
                await c.send({"state": {"updates": {
                    "avatar.alice": {"playerid": "alice", "name": "alice", "color": [1, 0, 0, 1],
                                     "components": [{"name": "hand.right", "position": [0, 1, 0],
                                                     "rotation": [0, 0, 0, 1]}]},
                    "interaction.pull": {"position": target, "particles": [end],
                                         "interaction_type": "spring", "scale": 1000.0,
                                         "owner.id": "alice"}}, "removals": []}})
                await c.until(lambda: c.positions()[end][1] > start[1] + 10.0,
                              "the free end to rise 10 nm towards the pull")
                # The other user saw alice's avatar and interaction.
                await watcher.until(lambda: "avatar.alice" in watcher.state
                                    and "interaction.pull" in watcher.state, "alice's avatar")
                await c.ws.close()
                await watcher.until(lambda: "avatar.alice" not in watcher.state
                                    and "interaction.pull" not in watcher.state,
                                    "alice's avatar and interaction gone with her")
                # Without the pull the filament springs back below half the lift.
                lifted = watcher.positions()[end][1] - start[1]
                await watcher.until(lambda: watcher.positions()[end][1] - start[1] < 0.5 * lifted,
                                    "the free end to fall back")
            run(check())
        finally:
            server.stop()
        self.assertIn("client 1", server.output())


class AvatarHands(unittest.TestCase):
    """A user's avatar hand is a particle hand: it waits parked below the scene, comes to where
    the avatar's hand is in the room (through the shared `scene` pose), pushes the filament, the
    user gets the feedback as haptics.<id>, and the hand goes back when the user leaves."""

    def test_an_avatar_hand_pushes_the_filament_and_its_user_feels_it(self):
        server = Server("hands_push.toml", "--hands", "2")
        try:
            async def check():
                c = await Client.connect(server.url)
                other = await Client.connect(server.url)
                await c.until(lambda: "particle.count" in c.frame and "scene" in c.state,
                              "the first frame and the scene's pose")
                pose = c.state["scene"]
                self.assertEqual(pose[3:7], [0, 0, 0, 1])  # not turned: room = t + s * nm
                t, s = pose[0:3], pose[7]
                self.assertEqual(pose[7:10], [s, s, s])
                # The hands are residues named "hand", after the scene's particles.
                names = c.frame["residue.names"]
                residues = struct.unpack("<%dI" % c.frame["particle.count"],
                                         c.frame["particle.residues"])
                hand = [names[r] == "hand" for r in residues]
                scene_n = hand.index(True)
                self.assertEqual(scene_n, 40)  # tsg run says so
                self.assertTrue(all(hand[scene_n:]))
                self.assertEqual(names.count("hand"), 4)  # 2 users, 2 hands each
                hand_n = (c.frame["particle.count"] - scene_n) // 4
                self.assertEqual(scene_n + 4 * hand_n, c.frame["particle.count"])
                self.assertGreater(hand_n, 20)
                bottom = min(p[1] for p in c.positions()[:scene_n])
                # Every hand waits parked 0.4 m (in the room) below the scene.
                for p in c.positions()[scene_n:]:
                    self.assertLess(p[1], bottom - 0.3 / s)
                xs = [p[0] for p in c.positions()[:scene_n]]
                end = xs.index(max(xs))
                e0 = c.positions()[end]
                room_end = [t[k] + s * e0[k] for k in range(3)]
                right = range(scene_n + hand_n, scene_n + 2 * hand_n)  # the first pair's right
                fingers_along_x = [0, -math.sqrt(0.5), 0, math.sqrt(0.5)]  # a turn about y

                def mean_y():
                    return sum(c.positions()[i][1] for i in right) / hand_n

                async def hand_at(dy):
                    # The wrist 17 cm behind the end, so the fingertips lie on it, dy above it.
                    wrist = [room_end[0] - 0.17, room_end[1] + dy, room_end[2]]
                    await c.send({"state": {"updates": {"avatar.bob": {
                        "playerid": "bob", "name": "bob", "color": [0, 1, 0, 1],
                        "components": [{"name": "headset", "position": [0, 1.6, 0],
                                        "rotation": [0, 0, 0, 1]},
                                       {"name": "hand.right", "position": wrist,
                                        "rotation": fingers_along_x}]}}, "removals": []}})
                    # The hand's particles around the wrist's height within its thickness
                    # (the joints' radii, about 1 cm).
                    await c.until(lambda: abs(mean_y() - (e0[1] + dy / s)) < 0.015 / s,
                                  "bob's right hand %g m above the end" % dy)

                await hand_at(0.05)
                for p in c.positions()[scene_n:scene_n + hand_n]:  # bob has no left hand
                    self.assertLess(p[1], bottom - 0.3 / s)
                for dy in [0.03, 0.02, 0.01, 0.0]:
                    await hand_at(dy)
                await c.until(lambda: c.positions()[end][1] < e0[1] - 10,
                              "the end pushed down 10 nm")
                await c.until(lambda: "haptics.bob" in c.state
                              and max(c.state["haptics.bob"]["hand.right"]["pressure"]) > 0,
                              "bob's glove pressed")
                h = c.state["haptics.bob"]
                self.assertEqual(h["sites"], ["thumb", "index", "middle", "ring", "little",
                                              "wrist"])
                for key in ["force_n", "pressure", "frequency", "amplitude"]:
                    self.assertEqual(len(h["hand.right"][key]), 6)
                self.assertGreater(max(h["hand.right"]["force_n"]), 0)
                self.assertLess(max(h["hand.right"]["force_n"]), 1e-9)  # piconewtons at most
                # A malformed scene pose closes that client only.
                await other.until(lambda: "haptics.bob" in other.state, "bob's haptics relayed")
                await other.send({"state": {"updates": {"scene": [1, 2]}, "removals": []}})
                with self.assertRaises(websockets.ConnectionClosed):
                    await other.until(lambda: False, "the close")
                await c.ws.close()
                watcher = await Client.connect(server.url)
                await watcher.until(lambda: "particle.count" in watcher.frame, "a first frame")
                self.assertNotIn("haptics.bob", watcher.state)
                await watcher.until(
                    lambda: max(watcher.positions()[i][1] for i in right) < bottom - 0.3 / s,
                    "bob's hand parked again")
            run(check())
        finally:
            server.stop()
        self.assertIn("client 1 (bob): hands 1 follow its avatar", server.output())
        self.assertIn("scene: not 10 finite numbers", server.output())


class Commands(unittest.TestCase):
    def test_commands_list_playback_and_parameters(self):
        server = Server("cantilever.toml", "--paused")
        try:
            async def check():
                c = await Client.connect(server.url)
                listed = (await c.command("commands/list"))["response"]
                for name in ["playback/play", "playback/pause", "playback/reset", "playback/step",
                             "tsg/set", "tsg/parameters"]:
                    self.assertIn(name, listed["list"])
                    self.assertIn(name, [e["name"] for e in listed["commands"]])
                p = (await c.command("tsg/parameters"))["response"]
                self.assertTrue(p["paused"])
                self.assertEqual(p["objects"][0]["type"], "tensegrity")
                self.assertGreater(p["objects"][0]["parameters"]["ei_n_m2"], 0)
                # Paused: positions do not change between frames.
                await c.until(lambda: c.frames_seen >= 3, "three frames")
                before = c.positions()
                await c.until(lambda: c.frames_seen >= 5, "two more frames")
                self.assertEqual(c.positions(), before)
                # Gravity on, then play: the free end sags.
                r = await c.command("tsg/set", table="environment", key="gravity",
                                    value=[0.0, -1e-4, 0.0])
                self.assertEqual(r["response"]["environment"]["gravity"], [0.0, -1e-4, 0.0])
                xs = [q[0] for q in before]
                end = xs.index(max(xs))
                await c.command("playback/play")
                await c.until(lambda: c.positions()[end][1] < before[end][1] - 5.0,
                              "the free end to sag 5 nm under gravity")
                # A live spring constant of the filament.
                k = p["objects"][0]["parameters"]["k_ap"]
                r = await c.command("tsg/set", table="object", object=p["objects"][0]["name"],
                                    key="k_ap", value=2 * k)
                self.assertAlmostEqual(r["response"]["objects"][0]["parameters"]["k_ap"], 2 * k)
                # Reset: a frame with index 0 again, at the scene's start.
                await c.command("playback/reset")
                await c.until(lambda: c.frame.get("frame.index") == 0, "the reset frame")
                # Errors are replies, not a closed connection.
                bad = await c.command("tsg/set", table="environment", key="drag", value=5.0)
                self.assertIn("drag", bad["exception"])
                unknown = await c.command("no/such")
                self.assertIn("commands/list", unknown["exception"])
            run(check())
        finally:
            self.assertEqual(server.stop(), 0, server.output())


class LabCommands(unittest.TestCase):
    def test_bend_and_calibrate_a_running_filament(self):
        server = Server("cantilever.toml", "--paused")
        try:
            async def check():
                c = await Client.connect(server.url)
                listed = (await c.command("commands/list"))["response"]["list"]
                self.assertIn("tsg/bend", listed)
                self.assertIn("tsg/calibrate", listed)
                p = (await c.command("tsg/parameters"))["response"]["objects"][0]
                name, ei = p["name"], p["parameters"]["ei_n_m2"]
                # The static bend: its EI is the one the parameters predict, its profile Eq. 28's.
                bend = (await c.command("tsg/bend", object=name))["response"]
                self.assertAlmostEqual(bend["ei_si"] / ei, 1.0, places=6)
                self.assertLess(bend["static"]["profile_max_error"], 0.02)
                # Calibrated to twice its EI: k_ap doubles (EI is linear in k_ap) and the
                # parameters say the new EI, within the calibration's tolerance.
                k = p["parameters"]["k_ap"]
                r = (await c.command("tsg/calibrate", object=name, ei_n_m2=2 * ei))["response"]
                self.assertAlmostEqual(r["calibrated"]["k_ap"] / k, 2.0, places=3)
                now = r["parameters"]["objects"][0]["parameters"]
                self.assertAlmostEqual(now["k_ap"], r["calibrated"]["k_ap"])
                self.assertAlmostEqual(now["ei_n_m2"] / (2 * ei), 1.0, places=3)
                # Asked the impossible: a reply saying why, the object unchanged, the server on.
                bad = await c.command("tsg/calibrate", object=name, ei_n_m2=1e-10)
                self.assertIn("exception", bad)
                again = (await c.command("tsg/parameters"))["response"]["objects"][0]
                self.assertAlmostEqual(again["parameters"]["k_ap"], now["k_ap"])
                unknown = await c.command("tsg/bend", object="no_such")
                self.assertIn("no tensegrity object", unknown["exception"])
            run(check())
        finally:
            self.assertEqual(server.stop(), 0, server.output())


class Shapes(unittest.TestCase):
    def test_a_shape_command_folds_the_bar(self):
        # fold_l.toml: a straight bar along x with a second set of rest lengths, an L (its own
        # trigger folds it at cycle 3000; the command does it at once).
        server = Server("fold_l.toml", "--paused")
        try:
            async def check():
                c = await Client.connect(server.url)
                p = (await c.command("tsg/parameters"))["response"]
                self.assertEqual(p["objects"][0]["shapes"], ["L", "initial"])
                bad = await c.command("tsg/shape", object="bar", shape="Z")
                self.assertIn("no shape 'Z'", bad["exception"])
                await c.until(lambda: "particle.count" in c.frame, "the first frame")
                straight = c.positions()
                xs = [q[0] for q in straight]
                end, length = xs.index(max(xs)), max(xs) - min(xs)
                self.assertIsNone((await c.command("tsg/shape", object="bar", shape="L"))["response"])
                await c.command("playback/play")
                # Deterministic in cycles: the far end leaves the straight line before the
                # scene's own trigger could have folded it.
                await c.until(lambda: abs(c.positions()[end][1] - straight[end][1]) > 0.01 * length,
                              "the far end to leave the straight line")
                self.assertLess(c.frame["system.simulation.counter"], 3000)
            run(check())
        finally:
            server.stop()


class Security(unittest.TestCase):
    def test_a_malformed_or_oversized_message_closes_that_client_only(self):
        server = Server("cantilever.toml")
        try:
            async def check():
                good = await Client.connect(server.url)
                for payload in [b"\xc1\x00\x01", msgpack.packb([1, 2]), b"\x00" * (2 << 20)]:
                    bad = await websockets.connect(server.url, max_size=None, close_timeout=1)
                    Client.opened.append(bad)
                    with self.assertRaises(websockets.ConnectionClosed):
                        await bad.send(payload)  # the 2 MiB one may be cut off while it goes
                        for _ in range(1000):
                            await asyncio.wait_for(bad.recv(), TIMEOUT)
                seen = good.frames_seen
                await good.until(lambda: good.frames_seen > seen + 2, "frames after the refusals")
            run(check())
        finally:
            server.stop()
        log = server.output()
        self.assertIn("MessagePack", log)
        self.assertIn("not a map", log)
        self.assertIn("more than 1048576 bytes", log)

    def test_a_token_is_checked_before_any_message(self):
        with tempfile.NamedTemporaryFile("w", suffix=".token") as f:
            f.write("0123456789abcdef0123456789abcdef\n")
            f.flush()
            server = Server("cantilever.toml", "--token-file", f.name)
            try:
                async def check():
                    for url in [server.url, server.url + "?token=wrong"]:
                        with self.assertRaises(websockets.InvalidStatusCode) as e:
                            await websockets.connect(url)
                        self.assertEqual(e.exception.status_code, 401)
                    c = await Client.connect(server.url + "?token=0123456789abcdef0123456789abcdef")
                    await c.until(lambda: "particle.count" in c.frame, "frames with the token")
                run(check())
            finally:
                server.stop()
        self.assertIn("refused: no token", server.output())
        self.assertIn("refused: a wrong token", server.output())

    def test_listening_beyond_loopback_makes_a_token(self):
        server = Server("cantilever.toml", "--bind", "0.0.0.0")
        try:
            log = server.output()
            self.assertIn("clients must give this token", log)
            token = log.split("(shown once): ")[1].split()[0]
            self.assertEqual(len(token), 32)

            async def check():
                with self.assertRaises(websockets.InvalidStatusCode):
                    await websockets.connect(server.url)
                c = await Client.connect(server.url + "?token=" + token)
                await c.until(lambda: "particle.count" in c.frame, "frames with the token")
            run(check())
        finally:
            server.stop()


class Discovery(unittest.TestCase):
    """NanoVer's Extremely Simple Service Discovery, heard as nanover.essd's DiscoveryClient
    hears it: a UDP socket on the port, each message one UTF-8 JSON object of at most 1024
    bytes with name, address, id, essd_version and services."""

    def listen(self):
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        s.bind(("", 0))  # a free port of its own, so that no other server's announcements reach it
        s.settimeout(TIMEOUT)
        return s

    def test_a_server_announces_where_nanover_clients_connect(self):
        listener = self.listen()
        server = Server("cantilever.toml", "--discovery-port", str(listener.getsockname()[1]),
                        "--name", "swarm on the lab machine")
        try:
            messages, times = [], []
            while len(messages) < 3:
                try:
                    data, _ = listener.recvfrom(4096)
                except socket.timeout:
                    self.fail("no announcement on port %d after %d (server exit status %s); it "
                              "said:\n%s" % (listener.getsockname()[1], len(messages),
                                             server.process.poll(), server.output()))
                self.assertLessEqual(len(data), 1024)
                messages.append(json.loads(data.decode("utf-8")))
                times.append(time.time())
            m = messages[0]
            self.assertEqual(set(m), {"name", "address", "id", "essd_version", "services"})
            self.assertEqual(m["name"], "swarm on the lab machine")
            self.assertEqual(m["address"], "127.0.0.1")  # bound to loopback: announced there
            self.assertEqual(m["essd_version"].split(".")[0], "1")
            self.assertEqual(m["services"], {"ws": server.port})
            self.assertTrue(all(x == m for x in messages), "one identity, every time")
            self.assertLess(times[2] - times[0], 3.0, "announced twice a second")

            async def check():  # what was announced is where a client finds the scene
                url = "ws://%s:%d/" % (m["address"], m["services"]["ws"])
                c = await Client.connect(url)
                await c.until(lambda: "particle.count" in c.frame, "a frame from the address")
            run(check())
        finally:
            server.stop()
            listener.close()

    def announced_on_nanovers_port(self, *args, wait=TIMEOUT):
        """Whether a server started with args is heard on NanoVer's port 54545 within wait
        seconds (other servers may be announcing there too: only this one's port counts)."""
        listener = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        listener.bind(("", 54545))
        server = Server("cantilever.toml", *args)
        try:
            deadline = time.time() + wait
            while time.time() < deadline:
                listener.settimeout(max(0.01, deadline - time.time()))
                try:
                    data, _ = listener.recvfrom(4096)
                except socket.timeout:
                    break
                if json.loads(data.decode("utf-8")).get("services", {}).get("ws") == server.port:
                    return True
            return False
        finally:
            server.stop()
            listener.close()

    def test_by_default_on_nanovers_port_and_not_with_port_0(self):
        self.assertTrue(self.announced_on_nanovers_port())
        self.assertFalse(self.announced_on_nanovers_port("--discovery-port", "0", wait=2.0))

if __name__ == "__main__":
    unittest.main(verbosity=2)
