"""Peer solvers driven on the bench workloads (optional; see bench/README.md)."""
