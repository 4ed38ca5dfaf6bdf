"""How the chair plans and follows a way, shared by the behaviors: clearance routes through what
was sensed (``routing``), manoeuvres for the whole footprint (``lattice``), their follower
(``tracking``), the glue that decides when a manoeuvre is needed (``manoeuvring``), and the pose
estimate the behaviors steer by (``localization``). Not the paper's algorithm: that is
``ateks.perception``."""
