"""The simulation and run library: engines, walls, observables, parameters, runs."""
