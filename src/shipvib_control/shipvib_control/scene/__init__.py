"""The 3D scene of a run (node ``scene``): the platform, its legs, the ship's hull and the sea as markers."""
