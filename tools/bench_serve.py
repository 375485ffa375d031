#!/usr/bin/python3
"""What `tsg serve` costs (docs/network.md, "Measured"): cycles per second of a scene served
to no client and to N clients (NanoVer frames at --rate), bytes each client receives per
second, and the latency from an interaction sent to the particle's motion seen in a frame.
Python on Debian's websockets and msgpack; loopback. Writes JSON.

  tools/bench_serve.py [--tsg build/release/src/app/tsg] [--scene examples/mt_swarm_128.toml]
                       [--clients 8] [--seconds 20] [--json out/bench_serve.json]
"""

import argparse
import asyncio
import json
import multiprocessing
import os
import struct
import subprocess
import tempfile
import time

import msgpack
import websockets


def serve(tsg, scene, seconds, clients, results):
    with tempfile.TemporaryDirectory() as d:
        port_file, summary = os.path.join(d, "port"), os.path.join(d, "summary.json")
        p = subprocess.Popen([tsg, "serve", scene, "--port", "0", "--port-file", port_file,
                              "--json", summary], stderr=subprocess.DEVNULL)
        while not os.path.exists(port_file):
            time.sleep(0.05)
        port = int(open(port_file).read())
        if clients:
            run_clients(port, clients, seconds, results)
        else:
            time.sleep(seconds)
        with open("/proc/%d/status" % p.pid) as f:
            rss = [l for l in f if l.startswith("VmRSS")][0].split()[1]
        p.send_signal(2)
        p.wait()
        with open(summary) as f:
            s = json.load(f)
        results["server_rss_kib_%d_clients" % clients] = int(rss)
        return s["cycles"] / s["seconds"], s


async def receiver(url, stop, stats):
    async with websockets.connect(url, max_size=None) as ws:
        while not stop.is_set():
            try:
                m = await asyncio.wait_for(ws.recv(), 1)
            except asyncio.TimeoutError:
                continue
            stats["bytes"] += len(m)
            stats["messages"] += 1


async def prober(url, stop, latencies):
    """Pulls particle 0 100 nm along +y and times until a frame shows it 5 nm up."""
    async with websockets.connect(url, max_size=None) as ws:
        positions = None
        while positions is None:
            m = msgpack.unpackb(await ws.recv())
            if "frame" in m and "particle.positions" in m["frame"]:
                positions = m["frame"]["particle.positions"]
        await asyncio.sleep(2)
        for probe in range(10):
            while True:  # the newest frame
                m = msgpack.unpackb(await ws.recv())
                if "frame" in m:
                    y0 = struct.unpack_from("<3f", m["frame"]["particle.positions"], 0)
                    break
            target = [y0[0], y0[1] + 100.0, y0[2]]
            sent = time.perf_counter()
            await ws.send(msgpack.packb({"state": {"updates": {"interaction.probe": {
                "position": target, "particles": [0], "interaction_type": "spring",
                "scale": 1e6, "max_force": 1e9}}, "removals": []}}))
            while True:
                m = msgpack.unpackb(await ws.recv())
                if "frame" in m:
                    y = struct.unpack_from("<3f", m["frame"]["particle.positions"], 0)[1]
                    if y > y0[1] + 5.0:
                        latencies.append(time.perf_counter() - sent)
                        break
            await ws.send(msgpack.packb({"state": {"updates": {},
                                                   "removals": ["interaction.probe"]}}))
            await asyncio.sleep(0.5)
        stop.set()


async def receivers(url, n, seconds):
    stop = asyncio.Event()
    stats = [{"bytes": 0, "messages": 0} for _ in range(n)]
    t0 = time.perf_counter()
    tasks = [asyncio.create_task(receiver(url, stop, s)) for s in stats]
    await asyncio.sleep(seconds)
    stop.set()
    await asyncio.gather(*tasks, return_exceptions=True)
    return stats, time.perf_counter() - t0


def receivers_process(url, n, seconds, out):
    out.put(asyncio.run(receivers(url, n, seconds)))


async def probe_for(url, seconds, latencies):
    probe = asyncio.create_task(prober(url, asyncio.Event(), latencies))
    await asyncio.sleep(seconds)
    probe.cancel()


def run_clients(port, n, seconds, results):
    """The N clients in a process of their own, the probe in this one: sharing one Python
    loop, a probe and a receiver of the swarm's 154 kB frames read 21 of its 30 frames a
    second, and the probe's own backlog entered its latency."""
    url = "ws://127.0.0.1:%d/" % port
    out = multiprocessing.Queue()
    others = multiprocessing.Process(target=receivers_process, args=(url, n, seconds, out))
    others.start()
    latencies = []
    asyncio.run(probe_for(url, seconds, latencies))
    stats, elapsed = out.get()
    others.join()
    results["bytes_per_client_per_s"] = sum(s["bytes"] for s in stats) / n / elapsed
    results["messages_per_client_per_s"] = sum(s["messages"] for s in stats) / n / elapsed
    results["interaction_latency_ms"] = sorted(1e3 * x for x in latencies)


def main():
    a = argparse.ArgumentParser()
    a.add_argument("--tsg", default="build/release/src/app/tsg")
    a.add_argument("--scene", default="examples/mt_swarm_128.toml")
    a.add_argument("--clients", type=int, default=8)
    a.add_argument("--seconds", type=float, default=20)
    a.add_argument("--json", default="out/bench_serve.json")
    o = a.parse_args()
    results = {"scene": o.scene, "clients": o.clients, "seconds": o.seconds}
    alone, _ = serve(o.tsg, o.scene, o.seconds, 0, results)
    served, summary = serve(o.tsg, o.scene, o.seconds, o.clients, results)
    results["cycles_per_s_no_client"] = alone
    results["cycles_per_s_with_clients"] = served
    results["throughput_lost"] = 1 - served / alone
    os.makedirs(os.path.dirname(o.json) or ".", exist_ok=True)
    tmp = o.json + ".tmp"
    with open(tmp, "w") as f:
        json.dump(results, f, indent=1)
    os.replace(tmp, o.json)
    print(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
