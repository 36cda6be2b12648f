from glob import glob

from setuptools import find_packages, setup

package_name = 'excitation_node'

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
    description='The ROS 2 node publishing the excitation (motor torque, gear mesh forces) of the model in tribo_common.excitation.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'excitation = excitation_node.ros.excitation:console_main',
        ],
    },
)
