#!/usr/bin/env python3
"""Deterministic trajectory for the synthetic MID-360 capture: 1.2 s of forward flight at 1.5 m
through the forest world, 1 m/s along +x with a 0.5 rad/s yaw turn, 100 Hz rows t,x,y,z,qw,qx,qy,qz.
    python3 hil/captures/gen_trajectory.py > hil/captures/forest_flight.trajectory.csv"""
import math
print("t,x,y,z,qw,qx,qy,qz")
x, y, yaw = -15.0, 0.0, 0.0
for k in range(121):
    t = k * 0.01
    yaw = 0.5 * t
    # position: integrate the heading-aligned 1 m/s velocity in closed form
    x = -15.0 + (math.sin(yaw) / 0.5)
    y = (1.0 - math.cos(yaw)) / 0.5
    print(f"{t:.2f},{x:.9f},{y:.9f},1.500000000,{math.cos(yaw/2):.12f},0,0,{math.sin(yaw/2):.12f}")
