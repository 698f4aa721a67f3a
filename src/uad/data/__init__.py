"""Data sources (synthetic town, nuScenes) that produce the batch of DESIGN.md §3."""
