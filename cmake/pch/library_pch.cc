// The owner of the libraries' precompiled header (library_pch.h); it defines nothing and is linked
// into nothing.
