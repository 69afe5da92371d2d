<?xml version="1.0" encoding="utf-8"?>
<!-- CoGiRo's body with its inertia about the joint origin (ref="joint"), from the numbers of CoGiRo_bodies.xml. -->
<bodies_system>
  <links display_range="-8 8 -6 6 0 6" view_angle="-37 32">
    <link_rigid num="1" name="CoGiRo">
      <joint type="SPATIAL_EULER_XYZ" q_initial="0 0 1 0 0 0"/>
      <physical>
        <mass>91.058</mass>
        <com_location>-0.034 -0.013 0.264</com_location>
        <end_location>0.0 0.0 0.0</end_location>
        <inertia ref="joint">
          <Ixx>42.95976717</Ixx>
          <Iyy>42.433641416</Iyy>
          <Izz>25.55965185</Izz>
          <Ixy>-0.493247636</Ixy>
          <Ixz>3.829336608</Ixz>
          <Iyz>-1.2264889439999997</Iyz>
        </inertia>
      </physical>
      <parent>
        <num>0</num>
        <location>0.0 0.0 0.0</location>
      </parent>
    </link_rigid>
  </links>
</bodies_system>
