"""One module per effector type; each defines `build() -> Model`. The hub is `rigid_hub`."""
