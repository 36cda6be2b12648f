from glob import glob

from setuptools import find_packages, setup

package_name = 'tribo_bearing_node'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'tests']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/launch', glob('launch/*.launch.py')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='tribosim developers',
    maintainer_email='tribosim@example.org',
    description='Lubricated (EHL) cylindrical roller bearing model and its ROS 2 service node (race forces and tangent matrices per co-simulation step).',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'bearing_service = tribo_bearing_node.ros.bearing_service:console_main',
        ],
    },
)
