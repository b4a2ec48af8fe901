# Simulated L515-like RGB-D camera: Embree ray casting over the World mesh, OpenCV ArUco textures.
find_package(embree 3 CONFIG QUIET)
if(TARGET embree)
  set(TUNNELFLY_EMBREE_LIB embree)
else()
  set(TUNNELFLY_EMBREE_LIB embree3)
endif()
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc aruco)
find_package(Threads REQUIRED)

# The world module is built by vehicle/sim/world; without it only the world-free parts link.
set(TUNNELFLY_SIM_SENSORS_WORLD_LIB "")
if(TARGET tunnelfly::sim_world)
  set(TUNNELFLY_SIM_SENSORS_WORLD_LIB tunnelfly::sim_world)
endif()

tunnelfly_module(sim_sensors
  SOURCES
    camera_config.cpp
    marker_texture.cpp
    pose_sampling.cpp
    procedural_texture.cpp
    ray_scene.cpp
    row_parallel.cpp
    rgbd_camera.cpp
    scene_appearance.cpp
    triangle_atlas.cpp
  PUBLIC_LIBS tunnelfly::common ${TUNNELFLY_SIM_SENSORS_WORLD_LIB}
  PRIVATE_LIBS ${TUNNELFLY_EMBREE_LIB} opencv_core opencv_imgproc opencv_aruco Threads::Threads)
