"""backsub generator: declarative effector models -> Kane's method -> C++ (Eigen) headers."""
from generator.codegen import generate, load_models  # noqa: F401
