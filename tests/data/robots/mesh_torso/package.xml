<?xml version="1.0"?>
<package format="3"><name>mesh_torso</name><version>0.1.0</version><description>ctamp test robot</description><maintainer email="ctamp@example.org">ctamp</maintainer><license>BSD</license></package>
