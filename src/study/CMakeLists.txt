# qs_study: the study runner (docs/study.md). The grid's tasks (study.cpp) run on local cores and,
# optionally, MPI ranks (sweep.cpp, ranks.cpp); it writes the tables that qs_analysis reads.
option(QS_MPI "Build the study runner with MPI (Debian's libopenmpi-dev)" OFF)
add_library(qs_study
  ranks.cpp
  study.cpp
  sweep.cpp
)
target_include_directories(qs_study PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(qs_study PUBLIC qs_experiments qs_io qs_analysis Threads::Threads)
if(QS_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(qs_study PUBLIC MPI::MPI_CXX)
  target_compile_definitions(qs_study PRIVATE QS_WITH_MPI)
endif()
