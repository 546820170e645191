"""Evaluation: running policies over seeded cases, summaries, run files, replays."""
