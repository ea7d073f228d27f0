# The bundled scenes, copied where the programs look for them (share/radiosity/assets beside
# bin/) and installed there.
file(GLOB RADIOSITY_ASSETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.gltf
     ${CMAKE_CURRENT_SOURCE_DIR}/*.glb ${CMAKE_CURRENT_SOURCE_DIR}/*.bin)
foreach(asset IN LISTS RADIOSITY_ASSETS)
  get_filename_component(name ${asset} NAME)
  configure_file(${asset} ${PROJECT_BINARY_DIR}/${RADIOSITY_ASSETS_INSTALL_DIR}/${name} COPYONLY)
endforeach()
install(FILES ${RADIOSITY_ASSETS} DESTINATION ${RADIOSITY_ASSETS_INSTALL_DIR})
