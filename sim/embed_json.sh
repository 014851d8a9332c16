#!/bin/sh
# Usage: embed_json.sh IN.json OUT.cc FUNCTION
# Writes a C++ source defining `const char* visim::FUNCTION()` returning the file's text, so a
# scene file in configs/ is the single source of the scene compiled into the tools.
set -eu
{
  echo '// Generated from '"$1"' by sim/embed_json.sh; edit the JSON, not this file.'
  echo '#include "sim/default_scene.h"'
  echo 'namespace visim {'
  echo "const char* $3() {"
  echo '  return R"visim_json('
  cat "$1"
  echo ')visim_json";'
  echo '}'
  echo '}  // namespace visim'
} > "$2"
