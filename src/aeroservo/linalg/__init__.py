"""Linear algebra: checked Riccati solves, the batched cost-grid kernel, transmission zeros, matrix checks and LQR statuses."""
