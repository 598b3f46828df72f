# weld_with_mate, but every operation only prints what it would do. The executor runs the
# operations in F's order (step 1: O1 and O4, step 2: O2, step 3: O3), so the output is
# in that order.


def report(operation_type, workpiece, machine_1, robot):
    print(f"{robot}: {operation_type} {workpiece} on", machine_1["Name"])


def operation1(operation_type, workpiece, machine_1, machine_2, robot):
    report(operation_type, workpiece, machine_1, robot)


def operation2(operation_type, workpiece, machine_1, machine_2, robot):
    report(operation_type, workpiece, machine_1, robot)


def operation3(operation_type, workpiece, machine_1, machine_2, robot):
    report(operation_type, workpiece, machine_1, robot)


def operation4(operation_type, workpiece, machine_1, machine_2, robot):
    report(operation_type, workpiece, machine_1, robot)


operation1("Transport", "W2", "Pallet", "Welding table", "Robot 1")
operation2("Transport", "W1", "Pallet", "Welding table", "Robot 1")
operation3("Weld", "W1", "Welding table", None, "Robot 2")
operation4("Weld", "W3", "Welding jig", None, "Robot 2")
