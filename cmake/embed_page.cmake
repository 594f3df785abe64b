# Embeds a web page in the library at build time (run with cmake -P):
#   -DPAGE=<page.html> -DOUTPUT=<file.cpp> -DSYMBOL=<name in cellplan::detail>
# The stylesheets and scripts the page links from its own folder are written inline, so
# the embedded page is one file that opens offline; links to other files (the plan's
# data, three.js) stay as they are, for the output folder to provide.
get_filename_component(dir "${PAGE}" DIRECTORY)
file(READ "${PAGE}" page)

string(REGEX MATCHALL "<link rel=\"stylesheet\" href=\"[^\"]+\">" links "${page}")
foreach(tag IN LISTS links)
  string(REGEX REPLACE ".*href=\"([^\"]+)\".*" "\\1" name "${tag}")
  if(EXISTS "${dir}/${name}")
    file(READ "${dir}/${name}" body)
    string(REPLACE "${tag}" "<style>\n${body}</style>" page "${page}")
  endif()
endforeach()

string(REGEX MATCHALL "<script src=\"[^\"]+\"></script>" scripts "${page}")
foreach(tag IN LISTS scripts)
  string(REGEX REPLACE ".*src=\"([^\"]+)\".*" "\\1" name "${tag}")
  if(EXISTS "${dir}/${name}")
    file(READ "${dir}/${name}" body)
    string(REPLACE "${tag}" "<script>\n${body}</script>" page "${page}")
  endif()
endforeach()

set(delimiter "CELLPLAN_PAGE")
string(FIND "${page}" ")${delimiter}\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${PAGE}: contains the raw-string delimiter )${delimiter}\"")
endif()
file(WRITE "${OUTPUT}.tmp"
  "// Generated from ${PAGE} by cmake/embed_page.cmake; edit the page, not this file.\n"
  "namespace cellplan::detail {\n"
  "extern const char* const ${SYMBOL};\n"
  "const char* const ${SYMBOL} = R\"${delimiter}(${page})${delimiter}\";\n"
  "}  // namespace cellplan::detail\n")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
