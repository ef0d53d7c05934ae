<?xml version="1.0"?>
<package format="2">
  <name>tooluse</name>
  <version>0.1.0</version>
  <description>Models of the tooluse scene: iCub-like right arm, rake, toy, table.</description>
  <maintainer email="tooluse@example.org">tooluse</maintainer>
  <license>MIT</license>
</package>
