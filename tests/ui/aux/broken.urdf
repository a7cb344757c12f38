<?xml version="1.0"?>
<!-- A URDF whose XML is cut off: the closing tags are missing. -->
<robot name="broken">
  <link name="base"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
