"""Compiler options shared by the noise and IMU libraries."""

# Random streams and noise must give bit-identical values on any conforming compiler: forbid
# contracting a*b+c into a fused multiply-add (which rounds once instead of twice).
DETERMINISTIC_COPTS = ["-ffp-contract=off"]
