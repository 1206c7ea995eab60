# A run the integrator gives up on: fixed gains far beyond the 1 kHz zero-order hold's
# stability bound (ARCHITECTURE.md, pitfall 11), no effort limits: the motion
# grows without bound within a fraction of a second.
name: py-blow-up
controller: {type: pd, rate_hz: 1000, kp0: 10, kd0: 2000, kd_max: 2000, energy_limit: 0.8, torque_limits: none}
initial: {q: [0.2, -0.8, 0.3, -1.0, 0.2, 0.1, 0.0], qd: 0.1}
model: {joint_stops: none}
duration: 1.0
integrator: {method: cvode-bdf, rtol: 1.0e-8, atol: 1.0e-10}
