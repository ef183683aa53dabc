"""The scene stage: the ``scene`` section's models (one per shape of fluid block and wall), their
checks, and ``build_scene``, which lays out the particles of a validated config once."""
