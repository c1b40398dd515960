"""Aerodynamics and models: Theodorsen loads, the airfoil and aircraft models, stability boundaries and the exact-flutter oracle."""
