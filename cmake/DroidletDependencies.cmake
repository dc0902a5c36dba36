# The core library's dependencies. Every dependency comes from Debian packages; nothing is
# downloaded during a build. The heavy ones (OpenCV, Assimp, FCL, Boost) belong to the components
# that use them and are looked up by droidlet_add_component() (top-level CMakeLists.txt).
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(SQLite3 REQUIRED)
