<?xml version="1.0"?>
<root>
  <!--This file stores intrinsic camera parameters used
   in the vpCameraParameters Class of ViSP available
   at https://visp.inria.fr/download/ .
   It can be read with the parse method of
   the vpXmlParserCamera class.-->
  <camera>
    <!--Name of the camera-->
    <name>left</name>
    <!--Size of the image on which camera calibration was performed-->
    <image_width>640</image_width>
    <image_height>480</image_height>
    <!--Intrinsic camera parameters computed for each projection model-->
    <model>
      <!--Projection model type-->
      <type>perspectiveProjWithoutDistortion</type>
      <!--Pixel ratio-->
      <px>554.07518856861577</px>
      <py>558.20141102826506</py>
      <!--Principal point-->
      <u0>360.08828463206646</u0>
      <v0>236.10517038047735</v0>
    </model>
    <model>
      <!--Projection model type-->
      <type>perspectiveProjWithDistortion</type>
      <!--Pixel ratio-->
      <px>533.52175450696325</px>
      <py>533.95912924365109</py>
      <!--Principal point-->
      <u0>344.51798129808094</u0>
      <v0>233.81976570542994</v0>
      <!--Undistorted to distorted distortion parameter-->
      <kud>-0.26976919161664131</kud>
      <!--Distorted to undistorted distortion parameter-->
      <kdu>0.3122571813451685</kdu>
    </model>
  </camera>
</root>
