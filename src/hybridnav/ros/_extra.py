"""What installs the ROS 2 dependencies, for the error the commands print without them."""

INSTALL_HINT = "pip install 'hybridnav[ros]'"
