# Plain C++, no GL and no window: glTF file -> Scene -> ElementMesh -> form-factor rows -> B per
# element -> vertex colours and files. One library per stage, each linking only the stages
# before it, so an arrow the wrong way fails to link.
add_subdirectory(common)
add_subdirectory(scene)
add_subdirectory(mesh)
add_subdirectory(form_factors)
add_subdirectory(solve)
add_subdirectory(output)
