"""The SDF models of the scene, shipped as package data (`package://tooluse/...`)."""
