from setuptools import find_packages, setup

package_name = 'hexapod_conformance'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Hexapod reactive locomotion maintainers',
    maintainer_email='maintainers@hexapod-reactive.org',
    description=('Checks a robot driver against the robot interface (docs/robot_interface.md): '
                 'topics, types, frames, rate, commands, watchdog, shutdown.'),
    license='Apache-2.0',
)
