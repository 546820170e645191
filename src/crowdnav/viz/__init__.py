"""Pictures, animations, the replay viewer and reports."""
