from setuptools import find_packages, setup

package_name = 'hexapod_interface'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', ['config/fastdds_profiles.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Hexapod reactive locomotion maintainers',
    maintainer_email='maintainers@hexapod-reactive.org',
    description='The robot interface: its topics, types, frames and QoS, command validation, '
                'start-up readiness and the node main every node of the graph uses.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'msg_echo = hexapod_interface.msg_echo:main',
        ],
    },
)
