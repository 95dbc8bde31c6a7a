# tests of module world
