# Robot profile of the default robot (format: docs/formats/robot_profile.md).
name: justin_torso
arms: [
