#!/usr/bin/env python3
"""bench-motornet.py [STEPS] [BATCH...]: MotorNet's arm26 (RigidTendonArm26 with
MujocoHillMuscle: a two-link arm and six muscles, a 10 ms step, Euler) stepped
STEPS times (default 2,000) under a changing command on one thread, for each
batch size (default 1 and 8,192), the plant alone, as `musclelab bench --plant`
steps musclelab's. The command is bench --plant's: muscle i at
0.5 + 0.5 sin(2 pi t / (0.37 + 0.15 i) + i), the commands computed before the
clock starts. Prints one line per batch: steps/s (control steps of the whole
batch per second) and arm-steps/s (steps/s times the batch).

Needs motornet 0.3.0 and torch: scripts/bench-motornet.sh makes a virtualenv
with them and runs this beside `musclelab bench --plant`.
"""
import math
import sys
import time

import motornet as mn
import torch

torch.set_num_threads(1)
steps = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
batches = [int(b) for b in sys.argv[2:]] or [1, 8192]
print(f"motornet {mn.__version__}, torch {torch.__version__}, 1 thread")
for batch in batches:
    arm = mn.effector.RigidTendonArm26(muscle=mn.muscle.MujocoHillMuscle())
    arm.reset(options={"batch_size": batch})
    n = arm.n_muscles
    dt = arm.dt
    commands = [
        torch.tensor(
            [[0.5 + 0.5 * math.sin(2 * math.pi * t * dt / (0.37 + 0.15 * i) + i) for i in range(n)]],
            dtype=torch.float32,
        ).expand(batch, n)
        for t in range(1000)
    ]
    with torch.no_grad():
        for k in range(min(100, steps)):  # warm-up, not timed
            arm.step(commands[k % 1000])
        start = time.perf_counter()
        for k in range(steps):
            arm.step(commands[k % 1000])
        wall = time.perf_counter() - start
    print(f"batch={batch} steps={steps} wall_s={wall:.3f} "
          f"steps_per_sec={steps / wall:.0f} arm_steps_per_sec={batch * steps / wall:.0f}")
