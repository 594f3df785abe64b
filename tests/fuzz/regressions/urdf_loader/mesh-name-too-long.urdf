<?xml version="1.0"?>
<!-- A mesh file name longer than the file system allows (NAME_MAX 255): std::filesystem::exists threw
     filesystem_error (ENAMETOOLONG) out of the loader; found by the URDF fuzzer. -->
<robot name="r">
  <link name="base"/>
  <joint name="j" type="fixed"><parent link="base"/><child link="a"/></joint>
  <link name="a"><collision><geometry><mesh filename="mmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmm.stl"/></geometry></collision></link>
</robot>
