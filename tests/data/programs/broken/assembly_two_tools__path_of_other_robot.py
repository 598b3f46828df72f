# Broken copy of assembly_two_tools/program.py (see cases.json). The one mistake:
# remembers the path home from each machine, for whichever robot planned it: Robot 1
# follows the path Robot 3 planned from the fixture.
# Expected: a skill error in move_by_path during O2 at the line marked '<- error'.

converted = {}

home_paths = {}


def robot_point(robot, machine, name):
    key = robot + ": " + machine["Name"] + "/" + name
    if key not in converted:
        converted[key] = convert_to_robot(robot, machine["Points"][name])
    return converted[key]


def pick_and_place(workpiece, machine_1, machine_2, robot, gripper):
    picking_point = compute_picking(robot, workpiece)
    picking_path = motion_plan(robot, picking_point)
    move_by_path(robot, picking_path)
    control_device(robot, gripper, "on", machine_1)
    place_path = motion_plan(robot, robot_point(robot, machine_2, "Place_Point"))
    move_by_path(robot, place_path)
    control_device(robot, gripper, "off", machine_2)
    if machine_2["Name"] not in home_paths:
        home_paths[machine_2["Name"]] = motion_plan(robot, "home")
    move_by_path(robot, home_paths[machine_2["Name"]])  # <- error


def transport_mounted(workpiece_name, machine_1, machine_2, robot):
    image = control_device(robot, "mounted_camera", "on", machine_1)
    workpiece = detect_object(image, workpiece_name)
    pick_and_place(workpiece, machine_1, machine_2, robot, "vacuum_gripper")


def transport_handheld(workpiece_name, machine_1, machine_2, robot):
    photo_path = motion_plan(robot, robot_point(robot, machine_1, "Photo_Point"))
    move_by_path(robot, photo_path)
    image = control_device(robot, "handheld_camera", "on", machine_1)
    workpiece = detect_object(image, workpiece_name)
    pick_and_place(workpiece, machine_1, machine_2, robot, "magnetic_gripper")


def assemble(workpiece_name, machine_1, robot, tool):
    # From home "camera" uses the fixture's mounted camera, even for Robot 1.
    image = control_device(robot, "camera", "on", machine_1)
    part = detect_object(image, workpiece_name)
    pose = compute_assembly_pose(robot, part)
    pose_path = motion_plan(robot, pose)
    move_by_path(robot, pose_path)
    control_device(robot, tool, "on", machine_1)
    insert_part(robot, pose)
    control_device(robot, tool, "off", machine_1)
    home_path = motion_plan(robot, "home")
    move_by_path(robot, home_path)


def operation1(operation_type, workpiece, machine_1, machine_2, robot):
    transport_mounted(workpiece, machine_1, machine_2, robot)


def operation2(operation_type, workpiece, machine_1, machine_2, robot):
    transport_handheld(workpiece, machine_1, machine_2, robot)


def operation3(operation_type, workpiece, machine_1, machine_2, robot):
    assemble(workpiece, machine_1, robot, "screwdriver")


def operation4(operation_type, workpiece, machine_1, machine_2, robot):
    transport_mounted(workpiece, machine_1, machine_2, robot)


def operation5(operation_type, workpiece, machine_1, machine_2, robot):
    assemble(workpiece, machine_1, robot, "assembly_tool")


operation1("Transport", "Base", "Rack", "Fixture", "Robot 3")
operation2("Transport", "P1", "Pallet", "Fixture", "Robot 1")
operation3("Assemble", "P1", "Fixture", None, "Robot 1")
operation4("Transport", "P2", "Pallet", "Fixture", "Robot 2")
operation5("Assemble", "P2", "Fixture", None, "Robot 2")
