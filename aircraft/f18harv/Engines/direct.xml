<?xml version="1.0"?>
<!-- A thruster that passes the engine's thrust straight through, along its own x axis. -->
<direct name="Direct">
</direct>
