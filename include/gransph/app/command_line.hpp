#pragma once
// Checks of the command line and the options files before PETSc reads them. PETSc answers a
// missing, unreadable or malformed options file with a long trace, and silently ignores words
// that are not options; here each such mistake is one line on stderr naming the file (and line)
// or the word.
namespace gransph {

/// True if the command line and the options files it names (and those they name in turn) can
/// be read as options; otherwise prints one line "gransph: error: ..." and returns false.
bool check_command_line(int argc, char** argv);

}  // namespace gransph
