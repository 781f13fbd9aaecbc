"""Online play (in progress): the transport seam and, for testing on one machine, a fake
network with seeded damage. The rollback protocol is built on these."""
