"""Design: LQR control laws, eigenvalue sensitivities and the tailoring procedure with its settings and history."""
