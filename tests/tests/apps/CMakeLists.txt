# tests of the command-line app
