# Example tools coupled through FIP.
add_subdirectory(mass)
