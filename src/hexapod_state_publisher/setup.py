from glob import glob

from setuptools import find_packages, setup

package_name = 'hexapod_state_publisher'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.rviz') + glob('config/*.json')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Hexapod reactive locomotion maintainers',
    maintainer_email='maintainers@hexapod-reactive.org',
    description='The robot model and its transforms (/robot_description, /tf, /tf_static) '
                'from /joint_states and /body/pose, as robot_state_publisher gives them.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'state_publisher = hexapod_state_publisher.state_publisher_node:main',
        ],
    },
)
