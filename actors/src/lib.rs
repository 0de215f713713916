//! radfarm-actors: the distributed system (server, client, ambient-store,
//! scanline-relay and one supervisor per partitioning strategy). It knows
//! pieces, scanlines, ambient records and clients, and never a ray.
