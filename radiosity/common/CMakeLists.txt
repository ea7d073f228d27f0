# What every stage shares: the InputError that carries a one-line message to the user, and
# files written whole or not at all (temporary file, then rename).
radiosity_add_library(radiosity_common atomic_file.cpp)
