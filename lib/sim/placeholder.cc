// Removed when lib/sim has real sources.
