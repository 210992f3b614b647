# qs_text: the text and file helpers that every reader and writer shares (docs/decisions/0009):
# numbers as text, the CSV rule, the JSON writer (nlohmann-json, Debian's nlohmann-json3-dev) and
# atomic file writes. It knows nothing of the engine, so that io, the study and the analysis all
# link it.
find_package(nlohmann_json 3 REQUIRED)
add_library(qs_text
  csv.cpp
  files.cpp
  json.cpp
  message.cpp
  numbers.cpp
)
target_include_directories(qs_text PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(qs_text PUBLIC nlohmann_json::nlohmann_json)
