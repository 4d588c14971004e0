"""Seakeeping of one ship model on its own: derived quantities, free decay, RAOs from regular-wave runs."""
