// Placeholder until the simulation world lands.
