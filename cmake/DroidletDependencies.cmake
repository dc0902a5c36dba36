# Every dependency comes from Debian packages; nothing is downloaded during a build.
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(SQLite3 REQUIRED)

# Optional heavy dependencies stay PRIVATE to the library (pimpl), so a user's build never
# includes their headers. Modules that need them add their libraries to DROIDLET_PRIVATE_LIBS.
set(DROIDLET_PRIVATE_LIBS "")
find_package(fcl QUIET)
find_package(ccd QUIET)
if(fcl_FOUND)
  list(APPEND DROIDLET_PRIVATE_LIBS fcl)
endif()
# Scene meshes of the habitat-like world (OBJ, glTF) are read through Assimp.
find_package(assimp REQUIRED)
list(APPEND DROIDLET_PRIVATE_LIBS assimp::assimp)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs dnn video objdetect face)
list(APPEND DROIDLET_PRIVATE_LIBS ${OpenCV_LIBS})
# The dashboard's HTTP + WebSocket server: Boost.Beast and Asio are header-only and live in the
# default include path, so nothing is linked (Boost::headers would add a definition to every
# compile of every target, for nothing).
find_package(Boost 1.74 REQUIRED)
