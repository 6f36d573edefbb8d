# Helpers of the build-time scripts that embed text files in C++ as string constants
# (src/render/embed_shaders.cmake, src/explore/embed_assets.cmake), run with cmake -P.

# Sets `out` to the content of `file` as a C++ raw string literal R"<delimiter>(...)<delimiter>";
# fails when the file contains the literal's closing delimiter.
function(voxbench_raw_string out file delimiter)
  file(READ "${file}" source)
  string(FIND "${source}" ")${delimiter}\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${file} contains the raw-string delimiter )${delimiter}\"")
  endif()
  set(${out} "R\"${delimiter}(${source})${delimiter}\"" PARENT_SCOPE)
endfunction()

# Writes `content` to `file` only when it changes, so that rebuilds stay incremental.
function(voxbench_write_if_changed file content)
  if(EXISTS "${file}")
    file(READ "${file}" old)
    if(old STREQUAL content)
      return()
    endif()
  endif()
  file(WRITE "${file}" "${content}")
endfunction()
